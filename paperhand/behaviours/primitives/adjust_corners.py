"""Slide the turned-up corner onto its target by visual feedback."""

from __future__ import annotations

from py_trees.common import Status
from pydantic import Field

from paperhand.behaviours.base import Primitive, PrimitiveUnavailable
from paperhand.behaviours.primitives._fold import DUAL_ARM, FoldParams, fold_label
from paperhand.behaviours.registry import primitive


class AdjustCornersParams(FoldParams):
    within_mm: float = Field(1.0, gt=0, description="stop at this marker distance")
    gain: float = Field(0.8, gt=0, le=1, description="error fraction corrected per look")
    press_force_n: float = Field(0.6, gt=0, le=5, description="force on the flap while sliding it")
    max_speed_mm_s: float = Field(20.0, gt=0, le=100, description="fingertip speed limit")
    max_looks: int = Field(40, gt=0, description="camera looks before giving up")


@primitive("adjust_corners", AdjustCornersParams, robots=DUAL_ARM, label=fold_label)
class AdjustCorners(Primitive[AdjustCornersParams]):
    """Slide the turned-up corner onto its target by visual feedback."""

    max_duration_s = 20.0

    def step(self) -> Status:
        raise PrimitiveUnavailable("adjust_corners is not implemented yet")
