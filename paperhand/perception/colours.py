"""The marker palette: colour name -> HSV detection range (OpenCV HSV, H in 0..179).

Task files may only name marker colours listed here; the validator asks :func:`known_colours`.
Each range covers the printed colour of the same name in :data:`paperhand.palette.RGB`, so
detection and rendering agree by construction of the palette, not by peeking at the world.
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


def known_colours() -> set[str]:
    return set(PALETTE)
