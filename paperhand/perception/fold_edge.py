"""Where a fold's outer edge lies, from the overhead image: where the sheet ends along a line
across the fold (its nose, which curves inward where the layers are not pressed yet), so that a
fold that slid or curls is pressed where it is, not where it was planned."""

from __future__ import annotations

import cv2
import numpy as np

from paperhand.perception.corners import rotation_from_quaternion
from paperhand.perception.surface import heights_above
from paperhand.robots.interface import CameraIntrinsics, Frame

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
    intr = frame.intrinsics
    bright = np.zeros(len(points), dtype=bool)
    for i, pixel in enumerate(_pixels(points, intr)):
        if pixel is not None:
            bright[i] = grey[pixel[1], pixel[0]] >= PAPER_MIN_GREY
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


def _pixels(points_xy: np.ndarray, intr: CameraIntrinsics) -> list[tuple[int, int] | None]:
    """The pixel each table point projects to, None outside the image."""
    rotation = rotation_from_quaternion(intr.pose.quaternion)
    out: list[tuple[int, int] | None] = []
    for x, y in points_xy:
        local = rotation.T @ (np.array([x, y, 0.0]) - intr.pose.position)
        u = round(intr.fx * local[0] / local[2] + intr.cx) if local[2] > 0 else -1
        v = round(intr.fy * local[1] / local[2] + intr.cy) if local[2] > 0 else -1
        inside = 0 <= u < intr.width and 0 <= v < intr.height
        out.append((u, v) if inside else None)
    return out
