"""What a task handles: a sheet with named points and marker colours, or a stack of cards.

Coordinates are millimetres in the sheet's own frame: origin at corner A, x along A→B, y along
A→D, as drawn in origami diagrams. This is plain data shared by the task language (which builds
it from YAML), behaviours (which read target points) and worlds (which build the paper).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

MARKER_SIDE_MM = 20.0
"""Side of the square colour marker a sheet carries at each marked point."""


@dataclass(frozen=True)
class SheetSpec:
    """A sheet (``kind="sheet"``) or a stack of identical cards (``kind="stack"``)."""

    size_mm: tuple[float, float]
    points: Mapping[str, tuple[float, float]] = field(default_factory=dict)
    markers: Mapping[str, str] = field(default_factory=dict)
    kind: str = "sheet"
    count: int = 1
    thickness_mm: float = 0.1
    mass_g: float | None = None

    def point(self, name: str) -> np.ndarray:
        """A named point in the sheet frame, in metres."""
        x, y = self.points[name]
        return np.array([x, y], dtype=float) / 1000.0

    @classmethod
    def square(cls, side_mm: float = 150.0) -> SheetSpec:
        """The seeds' origami sheet: corners A, B, C, D counter-clockwise from the origin."""
        s = side_mm
        return cls(
            size_mm=(s, s),
            points={"A": (0.0, 0.0), "B": (s, 0.0), "C": (s, s), "D": (0.0, s)},
            markers={"A": "orange", "B": "green", "C": "yellow", "D": "purple"},
        )
