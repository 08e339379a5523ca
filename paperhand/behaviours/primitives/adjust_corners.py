"""Move the turned-up corner onto its target by visual feedback."""

from __future__ import annotations

from collections.abc import Generator, Iterator

import numpy as np
from py_trees.common import Status
from pydantic import Field

from paperhand.behaviours.origami_target import Located, locate, steer_by
from paperhand.behaviours.origami_vision import tracker
from paperhand.behaviours.primitives._fold import (
    DUAL_ARM,
    PINCH,
    PRESS,
    FoldGeometry,
    FoldParams,
    ScriptedPrimitive,
    fold_label,
)
from paperhand.behaviours.registry import primitive
from paperhand.perception.corners import PARTIAL
from paperhand.perception.uncovered import cover_offset
from paperhand.robots.interface import ImpedanceSetpoint
from paperhand.sheet import MARKER_SIDE_MM


class AdjustCornersParams(FoldParams):
    within_mm: float = Field(
        1.5, gt=0, description="stop at this distance from the target (a hidden target's "
        "estimate is good to about a millimetre; the final alignment goes on by the sliver)"
    )
    gain: float = Field(0.7, gt=0, le=1, description="error fraction corrected per look")
    max_step_mm: float = Field(6.0, gt=0, le=30, description="largest correction per look")
    speed_mm_s: float = Field(20.0, gt=0, le=100, description="fingertip speed")
    lower_to_mm: float = Field(2.0, ge=0, le=20, description="final pinch height above the sheet")
    max_looks: int = Field(40, gt=0, description="camera looks before giving up")
    flatten_mm: float = Field(0.0, ge=0, le=80, description="nail presses the flap this far in")
    flatten_force_n: float = Field(0.5, ge=0, le=3, description="force of that press")
    cover_looks: int = Field(
        12, ge=0, le=60, description="looks of the final alignment, which moves the corner "
        "over what still shows of the target's marker (0: centroids only)"
    )
    cover_within_mm: float = Field(
        0.3, gt=0, le=5, description="final alignment ends when less shows than this width"
    )


@primitive("adjust_corners", AdjustCornersParams, robots=DUAL_ARM, label=fold_label)
class AdjustCorners(ScriptedPrimitive):
    """Move the turned-up corner onto its target by visual feedback.

    Each look compares the moving corner with where its target is now
    (:func:`~paperhand.behaviours.origami_target.locate`: seen, or hidden under the flap and
    placed by the fold that explains the frame) in the table plane, and moves the pinch by a
    fraction of the error, lowering it step by step: an overshoot past a hidden target is
    corrected as an undershoot is. Where the target cannot be told (the flap curls over the
    unpressed loop) but nothing contradicts its last whole sighting
    (:func:`~paperhand.behaviours.origami_target.steer_by`), the pinching fingertip, which holds
    the corner, steers onto that; the corner's marker, tilted on the curled flap, is not where
    the corner is. Once they agree, with the flap explained, the final alignment
    (:meth:`_cover`) covers what still shows of the target. Where the target cannot be told
    otherwise, it fails.
    """

    max_duration_s = 30.0

    def script(self) -> Iterator[Status | None]:
        p = self.params
        geometry = self.measured_fold()
        target = self.robot.fingertip_pose(PINCH).position.copy()
        if p.flatten_mm > 0:
            yield from self._flatten(target, geometry)
        error_mm = np.inf
        for look_number in range(p.max_looks):
            seen = self.look()
            height = target[2] - geometry.table_z
            where = locate(self.context, p.bring, p.onto)
            steering = not isinstance(where, Located)
            if isinstance(where, Located):
                aim = where.position
            else:
                kept = steer_by(self.context, p.bring, p.onto)
                if kept is None:
                    yield self.fail(f"cannot tell where {p.onto} is: {where.reason}")
                    return
                aim = kept
            if (isinstance(where, Located) and where.moving_xy is not None
                    and where.moving_shown >= PARTIAL):
                error = where.position[:2] - where.moving_xy
            elif not steering and p.bring in seen and not seen[p.bring].stale:
                error = aim[:2] - seen[p.bring].position[:2]
            else:
                # The marker is covered by the fingers, or lies on a flap that curls (no flat
                # fold explains the frame), where its centroid is not where the corner is: the
                # pinch itself says where the corner is (drawn onto the fingertip from below),
                # the target is the marker's corner.
                corner = geometry.onto_corner_at(aim)
                tip = self.robot.fingertip_pose(PINCH).position
                error = corner[:2] - tip[:2]
            error_mm = float(np.linalg.norm(error) * 1000)
            self.context.signal(f"adjust_{p.bring}{p.onto}_mm", error_mm)
            low = target[2] - geometry.table_z <= p.lower_to_mm / 1000.0 + 1e-4
            if error_mm <= p.within_mm and low:
                cover = "" if steering else (yield from self._cover(target))
                # The pinch ends where the corner is now: friction holds the fingertip a few
                # mm short of the target the looks built up, and a later command to that arm
                # would let it snap there, carrying the corner past its target.
                self._command(PINCH, self.robot.fingertip_pose(PINCH).position)
                self.feedback_message = (
                    f"{p.bring}–{p.onto} {error_mm:.2f} mm after {look_number} looks{cover}"
                )
                return
            step = error * p.gain
            limit = p.max_step_mm / 1000.0
            if np.linalg.norm(step) > limit:
                step *= limit / np.linalg.norm(step)
            target[:2] += step
            target[2] = geometry.table_z + max(p.lower_to_mm / 1000.0, height * 0.6)
            yield from self.move({PINCH: target.copy()}, p.speed_mm_s, settle_s=0.1)
        yield self.fail(f"{p.bring} still {error_mm:.1f} mm from {p.onto} after {p.max_looks} looks")

    def _cover(self, target: np.ndarray) -> Generator[None, None, str]:
        """Move the corner over what still shows of the target's marker until (almost)
        nothing shows. The corner is within ``within_mm`` of the target by now; the sliver,
        measured beside the flap around where the target is, is the most direct evidence of
        what is left, and the way to it is the way to move."""
        p = self.params
        colour = self.context.sheet.markers[p.onto]
        side = MARKER_SIDE_MM / 1000.0
        offset = None
        for look_number in range(p.cover_looks):
            self.look()
            where = locate(self.context, p.bring, p.onto)
            frame = tracker(self.context).frame
            if not isinstance(where, Located):
                return f"; cannot tell where {p.onto} is ({where.reason}), no final alignment"
            assert frame is not None  # the look above
            offset = cover_offset(frame, colour, where.position, side)
            self.context.signal(f"cover_{p.bring}{p.onto}_mm", offset.width_m * 1000)
            if offset.direction is None or offset.width_m * 1000 <= p.cover_within_mm:
                return f"; {p.onto}'s marker covered after {look_number} more"
            step = offset.direction * min(offset.width_m * p.gain, p.max_step_mm / 1000.0)
            target[:2] += step
            yield from self.move({PINCH: target.copy()}, p.speed_mm_s, settle_s=0.1)
        shown = 0.0 if offset is None else offset.width_m * 1000
        return f"; {shown:.1f} mm of {p.onto}'s marker still shows" if p.cover_looks else ""

    def _flatten(self, pinch: np.ndarray, geometry: FoldGeometry) -> Iterator[None]:
        """Press the flap's back flat behind the corner so that its marker faces the camera."""
        p = self.params
        spot = pinch.copy()
        spot[:2] += geometry.toward * p.flatten_mm / 1000.0
        spot[2] = geometry.table_z + 0.03
        yield from self.move({PRESS: spot}, 60.0)
        spot[2] = geometry.table_z + 0.0066
        yield from self.move({PRESS: spot}, p.speed_mm_s)
        self.robot.set_impedance(PRESS, ImpedanceSetpoint(target_force_n=p.flatten_force_n))
        yield from self.wait(0.3)
