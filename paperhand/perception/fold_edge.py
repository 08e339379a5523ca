"""Where a fold lies, from the overhead image: the straight edge of the folded sheet's outline
nearest the expected crease line (a fold that slid is pressed where it is, not where it was)."""

from __future__ import annotations

import cv2
import numpy as np

from paperhand.perception.corners import deproject
from paperhand.robots.interface import Frame

PAPER_MIN_GREY = 150
"""Paper is the bright part of the image; the table is dark."""


def fold_edge(
    frame: Frame, near: np.ndarray, direction: np.ndarray, band_m: float = 0.015
) -> tuple[np.ndarray, np.ndarray] | None:
    """A point and unit direction (table plane, m) of the sheet outline's straight edge within
    ``band_m`` of the line through ``near`` along ``direction``; None if too little is seen."""
    if frame.depth is None:
        raise ValueError(f"camera {frame.camera!r} gives no depth image")
    grey = cv2.cvtColor(frame.rgb, cv2.COLOR_RGB2GRAY)
    mask = (grey >= PAPER_MIN_GREY).astype(np.uint8)
    contours, _ = cv2.findContours(mask, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
    if not contours:
        return None
    outline = max(contours, key=cv2.contourArea).reshape(-1, 2)
    points = np.array([deproject(u, v, float(frame.depth[v, u]), frame.intrinsics)[:2]
                       for u, v in outline])
    unit = np.asarray(direction, dtype=float) / np.linalg.norm(direction)
    normal = np.array([-unit[1], unit[0]])
    close = points[np.abs((points - near[:2]) @ normal) < band_m]
    if len(close) < 10 or np.ptp(close @ unit) < 4 * band_m:
        return None
    vx, vy, x0, y0 = cv2.fitLine(close.astype(np.float32), cv2.DIST_HUBER, 0, 0.01, 0.01).ravel()
    found = np.array([vx, vy], dtype=float)
    if found @ unit < 0:
        found = -found
    return np.array([x0, y0], dtype=float), found
