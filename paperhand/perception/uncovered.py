"""What shows of a marker that another layer should cover: the uncovered sliver of a target.

When a folded corner lies exactly on its target corner, the flap's marker hides the target's
marker completely. Any offset uncovers a sliver of the target's colour beside the flap, on the
side the flap must still move to; its area over the marker's side is the offset's size. This
is a cleaner signal than comparing two centroids, since a finger over part of the moving
marker shifts its centroid, and the hidden target's centroid can only be its last sighting.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from paperhand.perception.colours import PALETTE
from paperhand.perception.corners import colour_mask, deproject
from paperhand.robots.interface import Frame


@dataclass(frozen=True)
class Sliver:
    """The visible pixels of one colour near a point: how many, their area on the surface
    they lie on (m², from depth) and their 3D centroid in the base frame."""

    pixels: int
    area_m2: float
    centroid: np.ndarray


def uncovered(frame: Frame, colour: str, near_xy: np.ndarray, radius_m: float) -> Sliver | None:
    """The pixels of ``colour`` whose 3D points lie within ``radius_m`` of ``near_xy`` in the
    table plane; None when there are none. Needs a depth image."""
    if frame.depth is None:
        raise ValueError(f"camera {frame.camera!r} gives no depth image")
    mask = colour_mask(cv2.cvtColor(frame.rgb, cv2.COLOR_RGB2HSV), PALETTE[colour])
    rows, cols = np.nonzero(mask)
    if rows.size == 0:
        return None
    intr = frame.intrinsics
    depth = frame.depth[rows, cols].astype(float)
    points = deproject(cols, rows, depth, intr)
    near = np.linalg.norm(points[:, :2] - np.asarray(near_xy)[:2], axis=1) <= radius_m
    if not near.any():
        return None
    area = float(np.sum((depth[near] / intr.fx) * (depth[near] / intr.fy)))
    return Sliver(int(near.sum()), area, points[near].mean(axis=0))


@dataclass(frozen=True)
class CoverOffset:
    """How far a marker lying on a hidden marker of the same size is off it: the uncovered
    sliver's width (its area over the marker side; exact for an offset along one side, up to
    √2 too large for a diagonal one) and the direction in the table plane from the lying
    marker toward the sliver, the way it must move to cover it (None when nothing shows)."""

    width_m: float
    direction: np.ndarray | None
    pixels: int


def cover_offset(
    frame: Frame, hidden_colour: str, lying_xy: np.ndarray, side_m: float
) -> CoverOffset:
    sliver = uncovered(frame, hidden_colour, lying_xy, 1.5 * side_m)
    if sliver is None:
        return CoverOffset(0.0, None, 0)
    towards = sliver.centroid[:2] - np.asarray(lying_xy)[:2]
    norm = float(np.linalg.norm(towards))
    direction = towards / norm if norm > 1e-6 else None
    return CoverOffset(sliver.area_m2 / side_m, direction, sliver.pixels)
