"""``top_sheet_separated``: the top sheet's marker is past the separation line x_sep.

x_sep is one sheet length (plus a margin) beyond the rest edge: a sheet whose rear edge is
there no longer overlaps the stack. Each new sighting (after a frame without one) adds one to
``context.memory["sheets_separated"]``, which ``sheets_separated`` reads.
"""

from __future__ import annotations

from pydantic import Field

from paperhand.behaviours import stack_vision
from paperhand.behaviours.base import Condition
from paperhand.behaviours.registry import condition
from paperhand.behaviours.stack_vision import StackCamera

SEPARATED_KEY = "sheets_separated"
SIGHTED_KEY = "top_sheet_sighted"


class TopSheetSeparatedParams(StackCamera):
    x_sep_mm: float = Field(96.0, gt=0.0, le=400.0, description="rear edge past this: free")
    min_strips: float = Field(0.5, gt=0.0, description="marker area that counts as a sheet")


@condition("top_sheet_separated", TopSheetSeparatedParams, robots=("senoo-hand",))
class TopSheetSeparated(Condition[TopSheetSeparatedParams]):
    """The top sheet's marker is past x_sep: it no longer overlaps the stack."""

    def evaluate(self) -> tuple[bool, str]:
        p, memory = self.params, self.context.memory
        strips = stack_vision.strips_past(self.context, p, p.x_sep_mm)
        seen = strips >= p.min_strips
        if seen and not memory.get(SIGHTED_KEY, False):
            memory[SEPARATED_KEY] = memory.get(SEPARATED_KEY, 0) + 1
            self.context.signal(SEPARATED_KEY, memory[SEPARATED_KEY])
        memory[SIGHTED_KEY] = seen
        return seen, f"{strips:.2f} strips past x_sep"
