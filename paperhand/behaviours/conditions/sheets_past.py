"""``sheets_past``: how many sheets have passed x_thd, against bounds: counted by the stack
camera from the edge markers (``sensor: camera``) or from the thickness the laser gauge reads
where it crosses the fed sheets (``sensor: laser``; the world places its beams at x_thd).
With ``laser_step`` the laser count comes from that one sensor instead, the world's beam at
that place: one sheet when it sees a distance step, none otherwise (it cannot count more)."""

from __future__ import annotations

import math
from typing import Literal

from pydantic import Field, model_validator

from paperhand.behaviours import stack_laser, stack_vision
from paperhand.behaviours.base import Condition
from paperhand.behaviours.registry import condition
from paperhand.behaviours.stack_laser import LaserGauge
from paperhand.behaviours.stack_vision import StackCamera


class SheetsPastParams(StackCamera, LaserGauge):
    at_least: int | None = Field(None, ge=0, description="holds when the count is ≥ this")
    at_most: int | None = Field(None, ge=0, description="holds when the count is ≤ this")
    sensor: Literal["camera", "laser"] = Field("camera", description="what counts the sheets")
    x_thd_mm: float = Field(
        12.0, gt=0.0, le=200.0, description="camera: threshold past the rest edge"
    )
    laser_step: str | None = Field(
        None, description="laser: count 0 or 1 by this sensor's step instead of the gauge"
    )
    step_range_mm: float = Field(stack_laser.STEP_RANGE_MM, gt=0.0, description="laser_step: a sheet nearer than this")

    @model_validator(mode="after")
    def _bounded(self) -> SheetsPastParams:
        if self.at_least is None and self.at_most is None:
            raise ValueError("give at_least, at_most or both")
        low, high = self.at_least, self.at_most
        if low is not None and high is not None and low > high:
            raise ValueError(f"at_least {low} > at_most {high}")
        return self


def _label(p: SheetsPastParams) -> str:
    low = "" if p.at_least is None else f"≥{p.at_least}"
    high = "" if p.at_most is None else f"≤{p.at_most}"
    return " ".join(s for s in (low, high) if s)


@condition(
    "sheets_past", SheetsPastParams, primary="at_least", robots=("senoo-hand",), label=_label
)
class SheetsPast(Condition[SheetsPastParams]):
    """Sheets past x_thd, counted from the marker area in the stack camera's image."""

    def evaluate(self) -> tuple[bool, str]:
        p = self.params
        if p.sensor == "laser" and p.laser_step is not None:
            reading = stack_laser.sheet_at(self.context, p.laser_step, p.step_range_mm)
            count = int(reading is not None)
            seen = f"{p.laser_step} {'reads a sheet' if count else 'sees none'}"
        elif p.sensor == "laser":
            count, thickness = stack_laser.sheets_between(self.context, p)
            seen = f"{thickness:.3f} mm thick at the laser"
        else:
            strips = stack_vision.strips_past(self.context, p, p.x_thd_mm)
            count = math.floor(strips + 0.5)
            seen = f"{strips:.2f} strips"
        self.context.signal("sheets_past", count)
        holds = (p.at_least is None or count >= p.at_least) and (
            p.at_most is None or count <= p.at_most
        )
        return holds, f"{count} sheet(s) past x_thd ({seen})"
