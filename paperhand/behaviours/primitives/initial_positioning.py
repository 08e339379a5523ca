"""Place the fingertips above their start points for a fold, from vision."""

from __future__ import annotations

from py_trees.common import Status
from pydantic import Field

from paperhand.behaviours.base import Primitive, PrimitiveUnavailable
from paperhand.behaviours.primitives._fold import DUAL_ARM, FoldParams, fold_label
from paperhand.behaviours.registry import primitive


class InitialPositioningParams(FoldParams):
    hover_mm: float = Field(30.0, gt=0, description="height above the table to wait at")
    speed_mm_s: float = Field(60.0, gt=0, le=100, description="fingertip travel speed")


@primitive("initial_positioning", InitialPositioningParams, robots=DUAL_ARM, label=fold_label)
class InitialPositioning(Primitive[InitialPositioningParams]):
    """Place the fingertips above their start points for a fold, from vision."""

    max_duration_s = 20.0

    def step(self) -> Status:
        raise PrimitiveUnavailable("initial_positioning is not implemented yet")
