"""Turn the pinched corner over the crease onto the fixed part."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
from py_trees.common import Status
from pydantic import Field

from paperhand.behaviours.primitives._fold import (
    DUAL_ARM,
    PINCH,
    FoldParams,
    ScriptedPrimitive,
    fold_label,
)
from paperhand.behaviours.registry import primitive


class TurningUpParams(FoldParams):
    speed_deg_s: float = Field(40.0, gt=0, le=180, description="angular speed about the crease")
    look_every_s: float = Field(
        0.1, gt=0, description="camera looks while turning: the target is last seen just "
        "before the flap covers it"
    )
    slack_mm: float = Field(8.0, ge=0, le=40, description="how far the corner dips toward the "
                            "crease mid-turn (flap loose, not taut)")
    holders_leave: bool = Field(
        False, description="the holders slide out once the corner is over (they drag the "
        "fixed part: nothing else holds it then)"
    )
    holder_lift_mm: float = Field(4.0, ge=0, le=20, description="their rise before sliding out")
    end_height_mm: float = Field(6.0, gt=0, le=60, description="corner height at the end")
    short_mm: float = Field(
        6.0, ge=0, le=40, description="the corner lands this much short of its target, toward "
        "the crease, so that the target's marker still shows beside it for adjust_corners (the "
        "pinching hand hides the far side of it)"
    )


@primitive("turning_up", TurningUpParams, robots=DUAL_ARM, label=fold_label)
class TurningUp(ScriptedPrimitive):
    """Turn the pinched corner over the crease onto the fixed part.

    The pinch carries the corner over the crease line while the holding fingers keep the
    fixed part down (they stay there until the layers are pinned: free, the fixed part would
    flip over instead). The camera keeps looking, so the
    target marker's last sighting is from just before the flap covers it.
    """

    max_duration_s = 20.0

    def script(self) -> Iterator[Status | None]:
        p = self.params
        geometry = self.measured_fold()
        start = self.robot.fingertip_pose(PINCH).position
        radius = float((start[:2] - geometry.mid) @ geometry.toward)
        along = float((start[:2] - geometry.mid) @ geometry.along)
        height0 = float(start[2] - geometry.table_z)
        # Polar about the crease line on the table: the corner never gets farther from it than
        # the paper reaches (a taut flap drags the fixed part), and dips by `slack_mm` on the
        # way so that the flap bends in a loop at the crease instead.
        landing = radius - p.short_mm / 1000.0
        rho0, rho1 = np.hypot(radius, height0), np.hypot(landing, p.end_height_mm / 1000.0)
        phi0 = np.arctan2(height0, radius)
        phi1 = np.pi - np.arctan2(p.end_height_mm / 1000.0, landing)
        duration = 180.0 / p.speed_deg_s
        t0 = next_look = self.now
        while True:
            s = min((self.now - t0) / duration, 1.0)
            phi = phi0 + (phi1 - phi0) * s
            rho = rho0 + (rho1 - rho0) * s - p.slack_mm / 1000.0 * np.sin(np.pi * s)
            self._command(PINCH, geometry.point(rho * np.cos(phi), along, rho * np.sin(phi)))
            if s >= 1.0:
                break
            if self.now >= next_look:
                self.look()
                next_look = self.now + p.look_every_s
            yield None
        yield from self.wait(0.3)
        if p.holders_leave:
            yield from self.holders_leave(geometry, p.holder_lift_mm / 1000.0)
        tip = self.robot.fingertip_pose(PINCH).position
        landed = float((tip[:2] - geometry.mid) @ geometry.toward)
        if landed > 0:
            yield self.fail(f"the pinch holding {p.bring} is still on its own side of the crease")
            return
        self.feedback_message = f"{p.bring} over the crease, {-landed * 1000:.0f} mm beyond it"
