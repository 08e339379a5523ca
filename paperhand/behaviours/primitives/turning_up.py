"""Turn the lifted part over the crease by pushing its back with one fingertip."""

from __future__ import annotations

from py_trees.common import Status
from pydantic import Field

from paperhand.behaviours.base import Primitive, PrimitiveUnavailable
from paperhand.behaviours.primitives._fold import DUAL_ARM, FoldParams, fold_label
from paperhand.behaviours.registry import primitive


class TurningUpParams(FoldParams):
    speed_deg_s: float = Field(60.0, gt=0, le=180, description="angular speed about the crease")
    over_deg: float = Field(150.0, gt=90, le=178, description="how far the flap is turned")
    hold_force_n: float = Field(1.0, ge=0, le=5, description="force of the holding finger")


@primitive("turning_up", TurningUpParams, robots=DUAL_ARM, label=fold_label)
class TurningUp(Primitive[TurningUpParams]):
    """Turn the lifted part over the crease by pushing its back with one fingertip."""

    max_duration_s = 20.0

    def step(self) -> Status:
        raise PrimitiveUnavailable("turning_up is not implemented yet")
