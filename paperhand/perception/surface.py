"""Heights of what the depth camera sees: at every pixel, or above given table points (sheet,
fingers, anything)."""

from __future__ import annotations

import numpy as np

from paperhand.perception.corners import deproject, rotation_from_quaternion
from paperhand.robots.interface import CameraIntrinsics, Frame


def surface_heights(frame: Frame) -> np.ndarray:
    """The height (m, base frame) of the surface each pixel of the depth image sees."""
    if frame.depth is None:
        raise ValueError(f"camera {frame.camera!r} gives no depth image")
    rows, cols = np.indices(frame.depth.shape)
    return deproject(cols.ravel(), rows.ravel(), frame.depth.ravel().astype(float),
                     frame.intrinsics)[:, 2].reshape(frame.depth.shape)


def table_pixels(
    intr: CameraIntrinsics, points_xy: np.ndarray
) -> list[tuple[float, float, int, int] | None]:
    """Where each (x, y) table point (base frame, m) projects: its sub-pixel (u, v) and the
    pixel (column, row) nearest it; None behind the camera or outside the image."""
    rotation = rotation_from_quaternion(intr.pose.quaternion)
    out: list[tuple[float, float, int, int] | None] = []
    for x, y in np.asarray(points_xy, dtype=float):
        local = rotation.T @ (np.array([x, y, 0.0]) - intr.pose.position)
        if local[2] <= 0:
            out.append(None)
            continue
        u = intr.fx * local[0] / local[2] + intr.cx
        v = intr.fy * local[1] / local[2] + intr.cy
        u0, v0 = round(u), round(v)
        inside = 0 <= u0 < intr.width and 0 <= v0 < intr.height
        out.append((u, v, u0, v0) if inside else None)
    return out


def heights_above(frame: Frame, points_xy: np.ndarray, window_px: int = 3) -> np.ndarray:
    """For each (x, y) in the base frame (m), the highest surface the depth image shows within
    ``window_px`` pixels of where that table point projects; NaN outside the image."""
    if frame.depth is None:
        raise ValueError(f"camera {frame.camera!r} gives no depth image")
    intr = frame.intrinsics
    out = np.full(len(points_xy), np.nan)
    for i, pixel in enumerate(table_pixels(intr, points_xy)):
        if pixel is None:
            continue
        u, v, u0, v0 = pixel
        rows = slice(max(v0 - window_px, 0), v0 + window_px + 1)
        cols = slice(max(u0 - window_px, 0), u0 + window_px + 1)
        nearest = float(np.min(frame.depth[rows, cols]))
        out[i] = deproject(u, v, nearest, intr)[2]
    return out
