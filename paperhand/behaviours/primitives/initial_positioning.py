"""Place the fingertips above their start points for a fold, from vision."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
from py_trees.common import Status
from pydantic import Field

from paperhand.behaviours.primitives._fold import (
    DUAL_ARM,
    HOLD,
    PINCH,
    SECOND_HOLD,
    FoldParams,
    ScriptedPrimitive,
    fold_geometry,
    fold_label,
    up,
)
from paperhand.behaviours.registry import primitive


class InitialPositioningParams(FoldParams):
    hover_mm: float = Field(25.0, gt=0, description="height above the table to wait at")
    speed_mm_s: float = Field(60.0, gt=0, le=100, description="fingertip travel speed")
    hold_from_crease_mm: float = Field(
        30.0, gt=0, description="holding fingers: distance from the crease on the `onto` side"
    )
    hold_spread_mm: float = Field(
        30.0, ge=0, le=60, description="two holding fingers this far apart along the crease (0: one)"
    )
    catch_inset_mm: float = Field(0.0, ge=0, le=15, description="pinch: fingertip inside `bring`")


@primitive("initial_positioning", InitialPositioningParams, robots=DUAL_ARM, label=fold_label)
class InitialPositioning(ScriptedPrimitive):
    """Place the fingertips above their start points for a fold, from vision.

    Measures the fold (crease = perpendicular bisector of the two markers) and stores it in
    ``memory["fold"]`` for the primitives that follow.
    """

    max_duration_s = 15.0

    def script(self) -> Iterator[Status | None]:
        p = self.params
        seen = self.look()
        missing = [n for n in (p.bring, p.onto) if n not in seen or seen[n].stale]
        if missing or len(seen) < 3:
            yield self.fail(f"cannot see the markers of {', '.join(missing) or 'the sheet'}")
            return
        geometry = fold_geometry(seen, p.bring, p.onto)
        self.context.memory["fold"] = geometry
        self.context.memory["fold_points"] = (p.bring, p.onto)
        catch = geometry.reach_m - p.catch_inset_mm / 1000.0 / 2**0.5
        hold = -p.hold_from_crease_mm / 1000.0
        hover = p.hover_mm / 1000.0
        half_spread = p.hold_spread_mm / 2000.0
        holders = {HOLD: geometry.point(hold, half_spread, hover)}
        if half_spread > 0:
            holders[SECOND_HOLD] = geometry.point(hold, -half_spread, hover)
        targets = {PINCH: geometry.point(catch, 0.0, hover), **holders}
        self.context.memory["catch"] = targets[PINCH]
        self.context.memory["hold"] = holders
        wrist = np.array([geometry.wrist_yaw, 0.0, 0.0])
        self.robot.set_joint_targets("left_wrist", wrist)
        self.robot.set_joint_targets("right_wrist", wrist)
        above = {t: v + up(0.06) for t, v in targets.items()}
        yield from self.move(above, 100.0)
        yield from self.move(targets, p.speed_mm_s, settle_s=0.2)
        t0 = self.now
        while True:
            errors = [
                float(((self.robot.fingertip_pose(t).position - v) ** 2).sum() ** 0.5)
                for t, v in targets.items()
            ]
            if max(errors) < 0.003 or self.now - t0 > 3.0:
                break
            yield None
        if max(errors) > 0.004:
            yield self.fail(f"fingertips did not reach their start ({max(errors) * 1000:.1f} mm)")
        self.feedback_message = f"crease {geometry.reach_m * 2000:.0f} mm from corner to corner"
