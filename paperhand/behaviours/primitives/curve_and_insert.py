"""Bend the sheet by sliding its edge to make a gap, then insert a finger under it."""

from __future__ import annotations

from py_trees.common import Status
from pydantic import Field

from paperhand.behaviours.base import Primitive, PrimitiveUnavailable
from paperhand.behaviours.primitives._fold import DUAL_ARM, FoldParams, fold_label
from paperhand.behaviours.registry import primitive


class CurveAndInsertParams(FoldParams):
    hold_from_bring_mm: float = Field(55.0, gt=0, description="holding finger, from `bring`")
    push_from_bring_mm: float = Field(8.0, ge=0, description="pushing finger start, from `bring`")
    slide_mm: float = Field(14.0, gt=0, le=40, description="slide that curves the sheet")
    press_force_n: float = Field(1.5, gt=0, le=5, description="force of both fingers when sliding")
    speed_mm_s: float = Field(20.0, gt=0, le=100, description="slide and insertion speed")


@primitive("curve_and_insert", CurveAndInsertParams, robots=DUAL_ARM, label=fold_label)
class CurveAndInsert(Primitive[CurveAndInsertParams]):
    """Bend the sheet by sliding its edge to make a gap, then insert a finger under it."""

    max_duration_s = 20.0

    def step(self) -> Status:
        raise PrimitiveUnavailable("curve_and_insert is not implemented yet")
