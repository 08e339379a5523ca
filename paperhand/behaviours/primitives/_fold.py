"""Parameters shared by the fold primitives: which point is brought onto which.

The crease of a valley fold that brings ``bring`` onto ``onto`` is their perpendicular
bisector, so a primitive derives it from the two points instead of taking it as input.
"""

from __future__ import annotations

from pydantic import Field

from paperhand.behaviours.registry import PointName
from paperhand.params import Params

DUAL_ARM = ("dual-arm",)


class FoldParams(Params):
    bring: PointName = Field(description="the point (corner) that the fold moves")
    onto: PointName = Field(description="the point it must land on")


def fold_label(params: FoldParams) -> str:
    return f"{params.bring}→{params.onto}"
