"""Parameters shared by the fold primitives: which point is brought onto which.

The crease of a valley fold that brings ``bring`` onto ``onto`` is their perpendicular
bisector, so a primitive derives it from the two points instead of taking it as input.
"""

from __future__ import annotations

from pydantic import Field, model_validator

from paperhand.behaviours.registry import PointName
from paperhand.params import Params

DUAL_ARM = ("dual-arm",)


class FoldParams(Params):
    bring: PointName = Field(description="the point (corner) that the fold moves")
    onto: PointName = Field(description="the point it must land on")

    @model_validator(mode="after")
    def _distinct(self) -> FoldParams:
        if self.bring == self.onto:
            raise ValueError(f"cannot fold {self.bring} onto itself: the crease is undefined")
        return self


def fold_label(params: FoldParams) -> str:
    return f"{params.bring}→{params.onto}"
