"""Joint-space PD control, τ = Kp (θ_ref − θ) − Kd θ̇, saturated at the torque limits."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class PDGains:
    kp: float
    """N·m/rad (or N/m for sliders)."""
    kd: float
    """N·m·s/rad."""


def pd_torque(
    target: np.ndarray,
    position: np.ndarray,
    velocity: np.ndarray,
    kp: np.ndarray,
    kd: np.ndarray,
    limits: np.ndarray,
) -> np.ndarray:
    """Torques for each joint; ``limits`` is (n, 2) lower/upper."""
    torque = kp * (target - position) - kd * velocity
    # np.minimum/maximum rather than np.clip: the same values at a third of the call's cost,
    # which counts at 1 kHz
    return np.minimum(np.maximum(torque, limits[:, 0]), limits[:, 1])
