"""Sheet count from the black edge markers of a staggered stack (Senoo et al. §3.4).

The camera looks perpendicular at the stack's face with image columns along the sheets' feed
direction. A sheet whose marked rear edge has moved past the threshold x_thd shows its marker
strip there; the black area past x_thd, divided by one sheet's visible strip, is the number of
sheets past x_thd. The view is a band across the sheets, so a strip spans the image height.
All functions are pure: image in, numbers out.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np


@dataclass(frozen=True)
class MarkerCalibration:
    """How image pixels map to the stack: scale, the reference column and one sheet's strip.

    ``reference_column`` is the image column of x = 0 (the top sheet's rear edge at rest);
    ``mm_per_px`` the scale on the sheet plane; ``strip_width_mm`` the width of marker one
    sheet shows (the stagger between sheets).
    """

    mm_per_px: float
    reference_column: float
    strip_width_mm: float
    direction: int = 1
    """+1 when x grows toward the image's right, −1 toward its left."""
    dark_level: int = 60

    def column(self, x_mm: float) -> int:
        """The pixel edge nearest ``x_mm`` (pixel c spans image coordinates [c, c + 1))."""
        return round(self.reference_column + self.direction * x_mm / self.mm_per_px)

    def past(self, image: np.ndarray, x_mm: float) -> np.ndarray:
        """The columns of ``image`` whose centres lie beyond ``x_mm`` in the feed direction."""
        column = max(0, min(image.shape[1], self.column(x_mm)))
        return image[:, column:] if self.direction > 0 else image[:, :column]


def calibration_from_pinhole(
    fx: float,
    cx: float,
    distance_mm: float,
    axis_x_mm: float,
    strip_width_mm: float,
    direction: int = 1,
    dark_level: int = 60,
) -> MarkerCalibration:
    """A camera ``distance_mm`` in front of the sheet plane, optical axis through x = axis."""
    mm_per_px = distance_mm / fx
    reference = cx - direction * axis_x_mm / mm_per_px
    return MarkerCalibration(mm_per_px, reference, strip_width_mm, direction, dark_level)


def marker_mask(rgb: np.ndarray, dark_level: int) -> np.ndarray:
    """uint8 mask (255 = marker) of pixels darker than ``dark_level`` on all channels."""
    grey = cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY)
    _, mask = cv2.threshold(grey, dark_level, 255, cv2.THRESH_BINARY_INV)
    return mask


def marker_area_px(rgb: np.ndarray, calibration: MarkerCalibration, x_mm: float) -> int:
    """Black pixels in the image past ``x_mm`` (columns whose centres lie beyond it)."""
    region = calibration.past(rgb, x_mm)
    if region.shape[1] == 0:
        return 0
    return cv2.countNonZero(marker_mask(np.ascontiguousarray(region), calibration.dark_level))


def strips_past(rgb: np.ndarray, calibration: MarkerCalibration, x_mm: float) -> float:
    """Marker area past ``x_mm`` in units of one sheet's strip (full image height)."""
    strip_px = rgb.shape[0] * calibration.strip_width_mm / calibration.mm_per_px
    return marker_area_px(rgb, calibration, x_mm) / strip_px


def sheets_past(rgb: np.ndarray, calibration: MarkerCalibration, x_mm: float) -> int:
    """Number of sheets whose marker is past ``x_mm``: the area in strips, rounded."""
    return int(np.floor(strips_past(rgb, calibration, x_mm) + 0.5))
