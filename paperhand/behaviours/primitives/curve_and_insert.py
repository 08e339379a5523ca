"""Slide the sheet's edge at `bring` onto the nail and pinch it (the gap the fold starts from)."""

from __future__ import annotations

from collections.abc import Iterator

from py_trees.common import Status
from pydantic import Field

from paperhand.behaviours.primitives._fold import (
    DUAL_ARM,
    PINCH,
    FoldParams,
    ScriptedPrimitive,
    fold_label,
    up,
)
from paperhand.behaviours.registry import primitive
from paperhand.robots.interface import ImpedanceSetpoint


class CurveAndInsertParams(FoldParams):
    press_force_n: float = Field(1.5, gt=0, le=5, description="force of both fingers")
    hold_force_n: float = Field(4.0, gt=0, le=6, description="force of the holding finger")
    slide_mm: float = Field(4.0, ge=0, le=20, description="slide of the edge toward `onto`")
    lift_mm: float = Field(10.0, gt=0, le=40, description="lift that proves the catch")
    speed_mm_s: float = Field(15.0, gt=0, le=100, description="slide and lift speed")


@primitive("curve_and_insert", CurveAndInsertParams, robots=DUAL_ARM, label=fold_label)
class CurveAndInsert(ScriptedPrimitive):
    """Slide the sheet's edge at `bring` onto the nail and pinch it (the gap the fold starts from).

    The holding finger presses the fixed part; the pinching finger presses the corner under
    impedance control, slides it toward `onto` so that the edge rides onto its nail, closes
    the pinch and lifts. Success is judged by the camera: the corner's marker must rise.
    """

    max_duration_s = 15.0

    def script(self) -> Iterator[Status | None]:
        p = self.params
        geometry = self.measured_fold()
        catch, hold = self.context.memory["catch"], self.context.memory["hold"]
        z = geometry.table_z + 0.0065
        yield from self.move({t: v * [1, 1, 0] + up(z) for t, v in hold.items()}, p.speed_mm_s)
        for holder in hold:
            self.robot.set_impedance(holder, ImpedanceSetpoint(target_force_n=p.hold_force_n))
        yield from self.move({PINCH: catch * [1, 1, 0] + up(z)}, p.speed_mm_s)
        self.robot.set_impedance(PINCH, ImpedanceSetpoint(target_force_n=p.press_force_n))
        yield from self.wait(0.3)
        slid = catch * [1, 1, 0] + up(z)
        slid[:2] -= geometry.toward * p.slide_mm / 1000.0
        yield from self.move({PINCH: slid}, p.speed_mm_s, settle_s=0.1)
        self.robot.set_grip(PINCH, True)
        yield from self.wait(0.05)
        self.robot.set_impedance(PINCH, None)
        yield from self.move({PINCH: slid + up(p.lift_mm / 1000.0)}, p.speed_mm_s, 0.2)
        seen = self.look()
        corner = seen.get(p.bring)
        if corner is None or corner.stale:
            yield self.fail(f"lost sight of {p.bring} while lifting it")
            return
        rise_mm = (corner.position[2] - geometry.table_z) * 1000.0
        if rise_mm < p.lift_mm / 3:
            yield self.fail(f"{p.bring} did not come up with the nail (rose {rise_mm:.1f} mm)")
            return
        self.feedback_message = f"{p.bring} caught, lifted {rise_mm:.1f} mm"
