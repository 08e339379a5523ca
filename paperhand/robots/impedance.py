"""Position-based impedance control along one axis (Namiki & Yokosawa 2021, §4.3, eq. 3).

The target impedance F - F_d = M Δz̈ + D Δż + K Δz, with Δz = z - z_d, discretised with the
control period T (backward differences) gives

    Δz(i) = [F - F_d + (D/T + 2M/T²) Δz(i-1) - (M/T²) Δz(i-2)] / (K + D/T + M/T²),

and z(i) = z_d(i) + Δz(i) becomes the commanded position. F is the measured force along the
axis on the fingertip (positive when the environment pushes back, i.e. when pressing).
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass
class PositionImpedance:
    target_force_n: float
    mass: float
    damping: float
    stiffness: float
    period_s: float
    max_offset_m: float = 0.02
    history: list[float] = field(default_factory=lambda: [0.0, 0.0])

    def update(self, force_n: float) -> float:
        """One control step: the new offset Δz (m) from the measured force."""
        t = self.period_s
        m_t2 = self.mass / t**2
        d_t = self.damping / t
        previous, before = self.history
        offset = (
            force_n - self.target_force_n + (d_t + 2 * m_t2) * previous - m_t2 * before
        ) / (self.stiffness + d_t + m_t2)
        offset = max(-self.max_offset_m, min(self.max_offset_m, offset))
        self.history = [offset, previous]
        return offset

    @property
    def offset_m(self) -> float:
        return self.history[0]
