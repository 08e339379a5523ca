"""The marker palette: colour name -> HSV detection range (OpenCV HSV, H in 0..179).

Task files may only name marker colours listed here; the validator asks :func:`known_colours`.
The rendered marker colours (``RGB``) are what the simulated world paints, so detection and
rendering agree by construction of the palette, not by peeking at the world.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class ColourRange:
    """Inclusive HSV bounds; ``hue`` may wrap (low > high) for reds."""

    hue: tuple[int, int]
    saturation: tuple[int, int] = (120, 255)
    value: tuple[int, int] = (70, 255)


PALETTE: dict[str, ColourRange] = {
    "orange": ColourRange(hue=(8, 20)),
    "yellow": ColourRange(hue=(24, 36)),
    "green": ColourRange(hue=(50, 80)),
    "purple": ColourRange(hue=(128, 155), saturation=(90, 255), value=(50, 255)),
}

RGB: dict[str, tuple[float, float, float]] = {
    "orange": (1.0, 0.45, 0.05),
    "yellow": (0.95, 0.85, 0.05),
    "green": (0.1, 0.75, 0.2),
    "purple": (0.55, 0.15, 0.75),
}


def known_colours() -> set[str]:
    return set(PALETTE)
