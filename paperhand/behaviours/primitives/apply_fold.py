"""Press the crease along its whole length under impedance control."""

from __future__ import annotations

from py_trees.common import Status
from pydantic import Field

from paperhand.behaviours.base import Primitive, PrimitiveUnavailable
from paperhand.behaviours.primitives._fold import DUAL_ARM, FoldParams, fold_label
from paperhand.behaviours.registry import primitive


class ApplyFoldParams(FoldParams):
    press_force_n: float = Field(3.0, gt=0, le=10, description="force of the pressing finger")
    hold_force_n: float = Field(1.5, ge=0, le=5, description="force of the finger fixing the flap")
    speed_mm_s: float = Field(25.0, gt=0, le=100, description="stroke speed along the crease")
    strokes: int = Field(2, ge=1, le=6, description="passes along the crease")
    mass_kg: float = Field(0.5, gt=0, description="impedance mass M_d")
    damping_ns_m: float = Field(60.0, gt=0, description="impedance damping D_d")
    stiffness_n_m: float = Field(300.0, ge=0, description="impedance stiffness K_d")


@primitive("apply_fold", ApplyFoldParams, robots=DUAL_ARM, label=fold_label)
class ApplyFold(Primitive[ApplyFoldParams]):
    """Press the crease along its whole length under impedance control."""

    max_duration_s = 20.0

    def step(self) -> Status:
        raise PrimitiveUnavailable("apply_fold is not implemented yet")
