"""Open a folded flap until it stands perpendicular to the lower part."""

from __future__ import annotations

from py_trees.common import Status
from pydantic import Field

from paperhand.behaviours.base import Primitive, PrimitiveUnavailable
from paperhand.behaviours.primitives._fold import DUAL_ARM, FoldParams, fold_label
from paperhand.behaviours.registry import primitive


class UnfoldingParams(FoldParams):
    stand_deg: float = Field(90.0, gt=0, le=180, description="flap angle to open to")
    speed_deg_s: float = Field(45.0, gt=0, le=180, description="angular speed about the crease")


@primitive("unfolding", UnfoldingParams, robots=DUAL_ARM, label=fold_label)
class Unfolding(Primitive[UnfoldingParams]):
    """Open a folded flap until it stands perpendicular to the lower part."""

    implemented = False
    max_duration_s = 20.0

    def step(self) -> Status:
        raise PrimitiveUnavailable("unfolding is not implemented yet")
