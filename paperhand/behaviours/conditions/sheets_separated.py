"""``sheets_separated``: how many separations the camera has seen (``top_sheet_separated``)."""

from __future__ import annotations

from pydantic import Field

from paperhand.behaviours.base import Condition
from paperhand.behaviours.conditions.top_sheet_separated import SEPARATED_KEY
from paperhand.behaviours.registry import condition
from paperhand.params import Params


class SheetsSeparatedParams(Params):
    at_least: int = Field(ge=1, le=10_000, description="holds once this many were seen")


@condition(
    "sheets_separated",
    SheetsSeparatedParams,
    primary="at_least",
    robots=("senoo-hand",),
    label=lambda p: f"≥{p.at_least}",
)
class SheetsSeparated(Condition[SheetsSeparatedParams]):
    """At least ``at_least`` sheets were seen completely separated in this run."""

    def evaluate(self) -> tuple[bool, str]:
        seen = int(self.context.memory.get(SEPARATED_KEY, 0))
        return seen >= self.params.at_least, f"{seen} separated"
