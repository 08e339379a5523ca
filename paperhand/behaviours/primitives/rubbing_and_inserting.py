"""Rub two folded layers apart and insert a finger into the gap."""

from __future__ import annotations

from py_trees.common import Status
from pydantic import Field

from paperhand.behaviours.base import Primitive, PrimitiveUnavailable
from paperhand.behaviours.primitives._fold import DUAL_ARM, FoldParams, fold_label
from paperhand.behaviours.registry import primitive


class RubbingAndInsertingParams(FoldParams):
    rub_mm: float = Field(6.0, gt=0, le=20, description="rubbing stroke of the two fingertips")
    rubs: int = Field(3, ge=1, le=10, description="number of rubbing strokes")
    insert_depth_mm: float = Field(25.0, gt=0, le=80, description="finger depth in the gap")


@primitive("rubbing_and_inserting", RubbingAndInsertingParams, robots=DUAL_ARM, label=fold_label)
class RubbingAndInserting(Primitive[RubbingAndInsertingParams]):
    """Rub two folded layers apart and insert a finger into the gap."""

    implemented = False
    max_duration_s = 20.0

    def step(self) -> Status:
        raise PrimitiveUnavailable("rubbing_and_inserting is not implemented yet")
