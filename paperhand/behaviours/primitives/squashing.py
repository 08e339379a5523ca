"""Open the gap and squash it flat, fingertips either side of the fold line."""

from __future__ import annotations

from py_trees.common import Status
from pydantic import Field

from paperhand.behaviours.base import Primitive, PrimitiveUnavailable
from paperhand.behaviours.primitives._fold import DUAL_ARM, FoldParams, fold_label
from paperhand.behaviours.registry import primitive


class SquashingParams(FoldParams):
    press_force_n: float = Field(2.0, gt=0, le=10, description="squashing force")
    speed_mm_s: float = Field(15.0, gt=0, le=100, description="squashing speed")


@primitive("squashing", SquashingParams, robots=DUAL_ARM, label=fold_label)
class Squashing(Primitive[SquashingParams]):
    """Open the gap and squash it flat, fingertips either side of the fold line."""

    implemented = False
    max_duration_s = 20.0

    def step(self) -> Status:
        raise PrimitiveUnavailable("squashing is not implemented yet")
