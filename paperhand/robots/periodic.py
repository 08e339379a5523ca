"""The periodic joint trajectory θ_i = α_i sin(ω (t − t0) + φ_i) + β_i of Senoo et al. (eq. 7).

A :class:`PeriodicStroke` is a :data:`~paperhand.robots.interface.JointReference`: the robot's
controller evaluates it at every control step. A stroke begins and ends on a *stroke
boundary*, the posture at phase ``boundary_rad`` (θ_b = α sin(φ + boundary) + β). Before its
start it blends from where the finger was to θ_b; after its last period it holds θ_b, so a
finger stopped on a boundary rests where the paper's finger rests: pressing the sheet.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Sinusoid:
    """Per-joint amplitude α, offset β, phase φ (rad) and one angular velocity ω (rad/s)."""

    amplitude: np.ndarray
    offset: np.ndarray
    phase: np.ndarray
    omega: float
    boundary_rad: float = 0.0

    @property
    def period_s(self) -> float:
        return 2 * math.pi / self.omega

    def at(self, elapsed_s: float) -> np.ndarray:
        """Joint positions ``elapsed_s`` after a boundary."""
        angle = self.omega * elapsed_s + self.phase + self.boundary_rad
        return self.amplitude * np.sin(angle) + self.offset

    @property
    def boundary_posture(self) -> np.ndarray:
        return self.at(0.0)


def _smoothstep(u: float) -> float:
    u = min(max(u, 0.0), 1.0)
    return u * u * (3.0 - 2.0 * u)


class PeriodicStroke:
    """``strokes`` periods of a sinusoid, approached from ``origin`` beginning at ``begin_s``.

    With ``lead_in`` the approach ends half a period before the boundary, at the opposite side
    of the path, and the finger reaches the boundary along its own path (a finger resting on
    its boundary starts without approach). ``strokes=None`` runs until
    :meth:`stop_at_next_boundary`.
    """

    def __init__(
        self,
        sinusoid: Sinusoid,
        begin_s: float,
        origin: np.ndarray,
        strokes: int | None = 1,
        approach_s: float = 0.0,
        lead_in: bool = False,
    ) -> None:
        self.sinusoid = sinusoid
        self.approach_s = approach_s
        self.lead_s = 0.5 * sinusoid.period_s if lead_in and approach_s > 0.0 else 0.0
        self._approach_from_s = begin_s
        self.start_s = begin_s + approach_s + self.lead_s
        self.origin = np.asarray(origin, dtype=float)
        self.strokes = strokes

    @property
    def end_s(self) -> float:
        if self.strokes is None:
            return math.inf
        return self.start_s + self.strokes * self.sinusoid.period_s

    def __call__(self, t: float) -> np.ndarray:
        if t < self.start_s - self.lead_s:
            if self.approach_s <= 0.0:
                return self.sinusoid.boundary_posture
            target = self.sinusoid.at(-self.lead_s)
            u = _smoothstep((t - self._approach_from_s) / self.approach_s)
            return self.origin + u * (target - self.origin)
        if t < self.start_s:
            return self.sinusoid.at(t - self.start_s)
        if t >= self.end_s:
            return self.sinusoid.boundary_posture
        return self.sinusoid.at(t - self.start_s)

    def finished(self, t: float) -> bool:
        return t >= self.end_s

    def strokes_done(self, t: float) -> int:
        if t < self.start_s:
            return 0
        done = int((t - self.start_s) // self.sinusoid.period_s)
        return done if self.strokes is None else min(done, self.strokes)

    def stop_at_next_boundary(self, t: float) -> float:
        """End at the first boundary at or after ``t``; returns that time."""
        if t < self.start_s:
            self.strokes = 0
        else:
            elapsed = (t - self.start_s) / self.sinusoid.period_s
            limit = math.inf if self.strokes is None else self.strokes
            self.strokes = int(min(math.ceil(elapsed - 1e-9), limit))
        return self.end_s
