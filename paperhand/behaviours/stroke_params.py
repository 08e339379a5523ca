"""Parameters of one finger's periodic stroke, θ_i = α_i sin(ω t + φ_i) + β_i (Senoo et al. eq. 7).

Shared by ``feed`` and ``return``; the defaults are the paper's Table 1. A stroke whose sweep
β ± α leaves a joint's range is refused at validation.
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np
from pydantic import Field, model_validator

from paperhand.params import Params
from paperhand.robots.periodic import Sinusoid
from paperhand.robots.senoo_hand import stroke_within_limits

_RAD = {"unit": "rad"}


class StrokeParams(Params):
    """MP (proximal, joint 1/3) and IP (distal, joint 2/4) sinusoids of one finger."""

    finger: ClassVar[str] = ""

    mp_offset_rad: float
    ip_offset_rad: float
    mp_amplitude_rad: float = Field(ge=0.0)
    ip_amplitude_rad: float = Field(ge=0.0)
    omega_rad_s: float = Field(8 * math.pi, gt=0.0, le=200.0, description="ω; 8π = 4 strokes/s")
    mp_phase_rad: float = Field(math.pi, json_schema_extra=_RAD)
    ip_phase_rad: float = Field(math.pi / 2, json_schema_extra=_RAD)
    strokes: int = Field(1, ge=1, le=1000, description="full periods before the primitive ends")
    boundary_rad: float = Field(
        0.0, description="phase (rad) at which strokes start and stop: the finger presses there"
    )
    approach_s: float = Field(0.08, gt=0.0, le=2.0, description="time to reach the boundary")
    lead_in: bool = Field(
        True, description="approach to the far side of the path, reach the boundary along it"
    )

    @model_validator(mode="after")
    def _within_joint_limits(self) -> StrokeParams:
        for joint, offset, amplitude in (
            (f"{self.finger}_mp", self.mp_offset_rad, self.mp_amplitude_rad),
            (f"{self.finger}_ip", self.ip_offset_rad, self.ip_amplitude_rad),
        ):
            ok, message = stroke_within_limits(joint, offset, amplitude)
            if not ok:
                raise ValueError(message)
        return self

    @property
    def period_s(self) -> float:
        return 2 * math.pi / self.omega_rad_s

    def sinusoid(self) -> Sinusoid:
        return Sinusoid(
            np.array([self.mp_amplitude_rad, self.ip_amplitude_rad]),
            np.array([self.mp_offset_rad, self.ip_offset_rad]),
            np.array([self.mp_phase_rad, self.ip_phase_rad]),
            self.omega_rad_s,
            self.boundary_rad,
        )


class FeedStroke(StrokeParams):
    """Feed finger (left, joints 1–2), Table 1."""

    finger: ClassVar[str] = "feed"

    mp_offset_rad: float = 0.20
    ip_offset_rad: float = 1.20
    boundary_rad: float = Field(5.297, description="phase where the tip presses the stack")
    mp_amplitude_rad: float = Field(0.10, ge=0.0)
    ip_amplitude_rad: float = Field(0.30, ge=0.0)


class ReturnStroke(StrokeParams):
    """Return finger (right, joints 3–4), Table 1."""

    finger: ClassVar[str] = "return"

    mp_offset_rad: float = -0.30
    ip_offset_rad: float = 1.30
    boundary_rad: float = Field(
        5.524, description="phase where the tip is farthest from the sheets: it rests clear"
    )
    lead_in: bool = False
    mp_amplitude_rad: float = Field(0.12, ge=0.0)
    ip_amplitude_rad: float = Field(0.20, ge=0.0)
