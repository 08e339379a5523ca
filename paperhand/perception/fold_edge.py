"""Where a fold's outer edge lies, from the overhead image: where the sheet ends along a line
across the fold (its nose, which curves inward where the layers are not pressed yet), so that a
fold that slid or curls is pressed where it is, not where it was planned."""

from __future__ import annotations

import cv2
import numpy as np

from paperhand.perception.surface import heights_above, table_pixels
from paperhand.robots.interface import Frame

PAPER_MIN_GREY = 150
"""Paper is the bright part of the image; the table is dark."""

TABLE_MAX_M = 0.003
"""Dark and no higher than this over the table: table (higher and dark: the robot's hand)."""


def outer_edge(
    frame: Frame, start: np.ndarray, direction: np.ndarray, length_m: float,
    table_z: float, step_m: float = 0.001,
) -> float | None:
    """How far from ``start`` along ``direction`` (table plane, m) the sheet ends: walking out
    from ``start``, which must show paper, the last paper before the first table; None where
    the walk starts off the paper, or something above the table (a hand) hides the way
    before the table shows."""
    if frame.depth is None:
        raise ValueError(f"camera {frame.camera!r} gives no depth image")
    unit = np.asarray(direction, dtype=float) / np.linalg.norm(direction)
    offsets = np.arange(0.0, length_m + 1e-9, step_m)
    points = np.asarray(start, dtype=float)[:2] + offsets[:, None] * unit
    heights = heights_above(frame, points, window_px=0) - table_z
    grey = cv2.cvtColor(frame.rgb, cv2.COLOR_RGB2GRAY)
    bright = np.zeros(len(points), dtype=bool)
    for i, pixel in enumerate(table_pixels(frame.intrinsics, points)):
        if pixel is not None:
            bright[i] = grey[pixel[3], pixel[2]] >= PAPER_MIN_GREY
    if not bright[0]:
        return None
    last = 0.0
    for offset, paper, height in zip(offsets, bright, heights, strict=True):
        if paper:
            last = float(offset)
        elif np.isnan(height) or height > TABLE_MAX_M:
            return None
        else:
            return last
    return None

