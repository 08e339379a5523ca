"""The colours markers are printed in: colour name -> RGB (0..1).

The world paints markers in these colours and perception's detection ranges
(:mod:`paperhand.perception.colours`) are chosen to cover them, so the two agree through this
module without either importing the other.
"""

from __future__ import annotations

RGB: dict[str, tuple[float, float, float]] = {
    "orange": (1.0, 0.45, 0.05),
    "yellow": (0.95, 0.85, 0.05),
    "green": (0.1, 0.75, 0.2),
    "purple": (0.55, 0.15, 0.75),
}
