"""The laser thickness gauge as the separation conditions see it (Senoo et al. §6.2): two
range sensors facing each other across the fed sheets; the gap between them less both
readings is the thickness of what lies between, and the thickness gives the sheet count. A
single sensor tells a sheet there or not by the step in distance ("one unit can detect the
presence or absence of paper overlaps by step detection")."""

from __future__ import annotations

import math

from pydantic import Field

from paperhand.behaviours.context import RunContext
from paperhand.params import Params


class LaserGauge(Params):
    """Which sensors, and the gauge's calibration (the card-stack rig's defaults)."""

    laser_front: str = "laser_front"
    laser_back: str = "laser_back"
    laser_gap_mm: float = Field(35.0, gt=0.0, description="distance between the two sensors")
    sheet_thickness_mm: float = Field(0.2, gt=0.0, description="one sheet, as the gauge reads it")
    sheet_spacing_mm: float = Field(
        0.0, ge=0.0, description="space the gauge reads between touching sheets"
    )


def thickness_mm(context: RunContext, gauge: LaserGauge, pair: tuple[str, str] | None = None) -> float:
    """What lies between a pair of sensors (mm, by default the gauge's own); 0 when either
    beam reaches no sheet."""
    front_name, back_name = pair or (gauge.laser_front, gauge.laser_back)
    front = context.robot.range_m(front_name)
    back = context.robot.range_m(back_name)
    if front < 0.0 or back < 0.0:
        return 0.0
    return max(0.0, gauge.laser_gap_mm - 1000.0 * (front + back))


def sheets_between(
    context: RunContext, gauge: LaserGauge, pair: tuple[str, str] | None = None
) -> tuple[int, float]:
    """(count, thickness mm). One sheet is told from more by a threshold halfway to two
    sheets' thickness; a count above one is approximate, since sheets fed out past the stack
    flare apart (a gap of a few tenths of a mm between them reads as more thickness)."""
    thickness = thickness_mm(context, gauge, pair)
    if thickness <= 0.0:
        return 0, thickness
    pitch = gauge.sheet_thickness_mm + gauge.sheet_spacing_mm
    if thickness < gauge.sheet_thickness_mm + 0.5 * pitch:
        return 1, thickness
    return max(2, math.floor((thickness + gauge.sheet_spacing_mm) / pitch + 0.5)), thickness


STEP_RANGE_MM = 42.0
"""A single sensor reads a sheet nearer than this (sheets there read about 35 mm; the return
finger at rest, 47.6 mm, lies beyond)."""


def sheet_at(context: RunContext, sensor: str, within_mm: float) -> float | None:
    """One sensor's reading (mm) when a sheet is there (nearer than ``within_mm``), else None."""
    reading = 1000.0 * context.robot.range_m(sensor)
    return reading if 0.0 < reading < within_mm else None
