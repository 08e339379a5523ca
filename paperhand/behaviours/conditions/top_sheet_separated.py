"""``top_sheet_separated``: the top sheet has left the stack, as the stack camera saw it.

A sheet whose marked rear edge passes x_sep overhangs the case floor by more than half its
length and drops off into the bin. The condition holds on the frame where a marker that was
seen past x_sep has left the view (none past x_sep minus a margin: under ``gone_strips``), and
on later checks at that same robot time. A card tipping over the floor's end shows a slanted
part of its marker that shrinks and grows again as it tumbles through the view (0.3 to 0.8
of a strip); taken as gone below half a strip, one card counted twice. Each such event
adds one to ``context.memory["sheets_separated"]``, which ``sheets_separated`` reads, and is
published as the signal ``sheets_seen_separated`` (the world's ``sheets_separated`` metric is
the ground truth).

With ``sensor: laser`` (cards without markers) the laser sensor where a sheet reaches just
before it drops (the world's ``laser_sep_mm``) plays the part of x_sep: a sheet is there when
the sensor reads a distance step (anything nearer than ``sep_range_mm``); the event is a sheet
there and then, for ``sep_gone_s``, none there nor at the sensor beside it nearer the stack
(``laser_sep_near_mm``), the laser's part of the gone margin. A sheet that stops with its edge
at the x_sep beam slips in and out of it as the fingers press and return (gone for up to
0.37 s, then back: seeds 5, 6 and 9 of sheet-separation-fast with the laser); it still
crosses the beam beside it, and taking it as gone counted it twice.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from paperhand.behaviours import stack_laser, stack_vision
from paperhand.behaviours.base import Condition
from paperhand.behaviours.registry import condition
from paperhand.behaviours.stack_laser import LaserGauge
from paperhand.behaviours.stack_vision import StackCamera

SEPARATED_KEY = "sheets_separated"
SIGHTED_KEY = "top_sheet_sighted"
EVENT_KEY = "top_sheet_separated_at"
LAST_SEEN_KEY = "top_sheet_last_seen_at"


class TopSheetSeparatedParams(StackCamera, LaserGauge):
    sensor: Literal["camera", "laser"] = Field("camera", description="what sees the sheets")
    laser_sep: str = "laser_sep"
    laser_sep_near: str = "laser_sep_near"
    sep_range_mm: float = Field(stack_laser.STEP_RANGE_MM, gt=0.0, description="laser_sep: a sheet nearer than this")
    sep_gone_s: float = Field(0.05, ge=0.0, description="laser_sep: no sheet for this long")
    x_sep_mm: float = Field(55.0, gt=0.0, le=400.0, description="past this a sheet drops off")
    gone_margin_mm: float = Field(
        20.0, ge=0.0, description="gone means no marker past x_sep minus this margin"
    )
    min_strips: float = Field(0.5, gt=0.0, description="marker area that counts as a sheet")
    gone_strips: float = Field(
        0.1, gt=0.0, description="gone: less marker area than this past x_sep minus the margin"
    )


@condition("top_sheet_separated", TopSheetSeparatedParams, robots=("senoo-hand",))
class TopSheetSeparated(Condition[TopSheetSeparatedParams]):
    """The top sheet passed x_sep and then left the camera's view: it is off the stack."""

    def evaluate(self) -> tuple[bool, str]:
        p, memory, now = self.params, self.context.memory, self.now
        if memory.get(EVENT_KEY) == now:
            return True, "top sheet left the stack"
        if p.sensor == "laser":
            return self._by_laser()
        strips = stack_vision.strips_past(self.context, p, p.x_sep_mm)
        if strips >= p.min_strips:
            memory[SIGHTED_KEY] = True
            return False, f"top sheet past x_sep ({strips:.2f} strips)"
        if not memory.get(SIGHTED_KEY, False):
            return False, "no sheet past x_sep"
        near = stack_vision.strips_past(self.context, p, p.x_sep_mm - p.gone_margin_mm)
        if near >= p.gone_strips:
            return False, f"top sheet still in view near x_sep ({near:.2f} strips)"
        return self._separated()

    def _by_laser(self) -> tuple[bool, str]:
        p, memory = self.params, self.context.memory
        reading = stack_laser.sheet_at(self.context, p.laser_sep, p.sep_range_mm)
        if reading is not None:
            memory[SIGHTED_KEY] = True
            memory[LAST_SEEN_KEY] = self.now
            return False, f"a sheet at the x_sep laser ({reading:.2f} mm)"
        if not memory.get(SIGHTED_KEY, False):
            return False, "no sheet at the x_sep laser"
        near = stack_laser.sheet_at(self.context, p.laser_sep_near, p.sep_range_mm)
        if near is not None:
            memory[LAST_SEEN_KEY] = self.now
            return False, f"the sheet is still at the laser beside x_sep ({near:.2f} mm)"
        if self.now - memory.get(LAST_SEEN_KEY, self.now) < p.sep_gone_s:
            return False, "the sheet at the x_sep laser may be back"
        return self._separated()

    def _separated(self) -> tuple[bool, str]:
        memory = self.context.memory
        memory[SIGHTED_KEY] = False
        memory[EVENT_KEY] = self.now
        memory[SEPARATED_KEY] = memory.get(SEPARATED_KEY, 0) + 1
        self.context.signal("sheets_seen_separated", memory[SEPARATED_KEY])
        return True, "top sheet left the stack"
