"""Press the fold flat and along its crease under impedance control, then let go."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
from py_trees.common import Status
from pydantic import Field

from paperhand.behaviours.primitives._fold import (
    DUAL_ARM,
    HOLD,
    PINCH,
    PRESS,
    FoldGeometry,
    FoldParams,
    ScriptedPrimitive,
    fold_label,
    up,
)
from paperhand.behaviours.registry import primitive
from paperhand.robots.interface import ImpedanceSetpoint


class ApplyFoldParams(FoldParams):
    press_force_n: float = Field(3.0, gt=0, le=10, description="force of the pressing nail")
    hold_force_n: float = Field(1.0, ge=0, le=5, description="force of the pinch on the corner")
    speed_mm_s: float = Field(25.0, gt=0, le=100, description="stroke speed")
    strokes: int = Field(1, ge=1, le=6, description="passes along the crease")
    loop_start_mm: float = Field(30.0, gt=0, le=80, description="first press, before the crease")
    end_margin_mm: float = Field(4.0, ge=0, le=30, description="stroke stops short of the ends")
    mass_kg: float = Field(0.5, gt=0, description="impedance mass M_d")
    damping_ns_m: float = Field(60.0, gt=0, description="impedance damping D_d")
    stiffness_n_m: float = Field(300.0, ge=0, description="impedance stiffness K_d")


@primitive("apply_fold", ApplyFoldParams, robots=DUAL_ARM, label=fold_label)
class ApplyFold(ScriptedPrimitive):
    """Press the fold flat and along its crease under impedance control, then let go.

    The pinch presses the corner onto its target while the holding finger keeps the fixed part
    down; the nail comes down on the loop short of the crease, flattens it toward the crease,
    strokes the whole crease, and lifts. Then the holding finger slides out from under the
    flap, and the pinch opens and slides out.
    """

    max_duration_s = 40.0

    def script(self) -> Iterator[Status | None]:
        p = self.params
        geometry = self.measured_fold()
        setpoint = ImpedanceSetpoint(
            target_force_n=p.press_force_n, mass=p.mass_kg, damping=p.damping_ns_m,
            stiffness=p.stiffness_n_m,
        )
        pinch = self.robot.fingertip_pose(PINCH).position.copy()
        if p.hold_force_n > 0:
            self._command(PINCH, pinch * [1, 1, 0] + up(geometry.table_z + 0.0065))
            self.robot.set_impedance(PINCH, ImpedanceSetpoint(target_force_n=p.hold_force_n))
        half = geometry.reach_m - p.end_margin_mm / 1000.0
        before = -p.loop_start_mm / 1000.0
        self.robot.set_impedance(PRESS, None)
        lifted = self.robot.fingertip_pose(PRESS).position + up(0.03)
        yield from self.move({PRESS: lifted}, 40.0)
        yield from self.move({PRESS: geometry.point(before, 0.0, 0.06)}, 60.0)
        yield from self.move({PRESS: geometry.point(before, 0.0, 0.0062)}, p.speed_mm_s)
        self.robot.set_impedance(PRESS, setpoint)
        yield from self.wait(0.3)
        on_crease = 0.001
        yield from self.move({PRESS: geometry.point(on_crease, 0.0, 0.0062)}, p.speed_mm_s)
        for _ in range(p.strokes):
            for end in (half, -half, 0.0):
                yield from self.move({PRESS: geometry.point(on_crease, end, 0.0062)}, p.speed_mm_s)
        force = float(self.robot.fingertip_force(PRESS)[2])
        self.robot.set_impedance(PRESS, None)
        yield from self.move({PRESS: geometry.point(on_crease, 0.0, 0.06)}, 40.0)
        yield from self._holder_leaves(geometry)
        self.robot.set_impedance(PINCH, None)
        self.robot.set_grip(PINCH, False)
        pinch = self.robot.fingertip_pose(PINCH).position.copy()
        out = np.r_[-geometry.toward * 0.03, 0.0]
        yield from self.move({PINCH: pinch + out}, 15.0)
        yield from self.move({PINCH: pinch + out + up(0.05)}, 30.0, settle_s=0.5)
        self.feedback_message = f"crease pressed, last force {force:.2f} N"

    def _holder_leaves(self, geometry: FoldGeometry) -> Iterator[None]:
        """The holding finger slides out from under the flap once the crease holds the fold
        (earlier, the uncreased fixed half would spring over)."""
        hold = self.robot.fingertip_pose(HOLD).position.copy()
        self.robot.set_impedance(HOLD, None)
        out = np.r_[-geometry.toward * 0.06, 0.0]
        yield from self.move({HOLD: hold + up(0.002)}, 10.0)
        yield from self.move({HOLD: hold + out + up(0.002)}, 20.0)
        yield from self.move({HOLD: hold + out + up(0.05)}, 40.0)
        self.robot.release_fingertip(HOLD)
