"""What shows of a marker that another layer should cover: the uncovered sliver of a target.

When a folded corner lies exactly on its target corner, the flap's marker hides the target's
marker completely. Any offset uncovers a sliver of the target's colour beside the flap, on the
side the flap must still move to. For two markers of one size and orientation offset by
(dx, dy), the sliver's area over the marker's side is ``|dx| + |dy| - |dx||dy| / side``: the
offset itself along one side, up to √2 times it along a diagonal. So that width over √2 is a
lower bound of the offset, and stays one where a finger covers part of the sliver.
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


def pixels_near(frame: Frame, colour: str, near_xy: np.ndarray, radius_m: float) -> tuple[
    np.ndarray, np.ndarray, np.ndarray, np.ndarray
]:
    """Rows, columns, depths and 3D points (k×3) of the pixels of ``colour`` whose 3D points
    lie within ``radius_m`` of ``near_xy`` in the table plane. Needs a depth image."""
    if frame.depth is None:
        raise ValueError(f"camera {frame.camera!r} gives no depth image")
    mask = colour_mask(cv2.cvtColor(frame.rgb, cv2.COLOR_RGB2HSV), PALETTE[colour])
    rows, cols = np.nonzero(mask)
    depth = frame.depth[rows, cols].astype(float)
    points = deproject(cols, rows, depth, frame.intrinsics).reshape(-1, 3)
    near = np.linalg.norm(points[:, :2] - np.asarray(near_xy)[:2], axis=1) <= radius_m
    return rows[near], cols[near], depth[near], points[near]


def uncovered(frame: Frame, colour: str, near_xy: np.ndarray, radius_m: float) -> Sliver | None:
    """The pixels of ``colour`` whose 3D points lie within ``radius_m`` of ``near_xy`` in the
    table plane; None when there are none."""
    _, _, depth, points = pixels_near(frame, colour, near_xy, radius_m)
    if depth.size == 0:
        return None
    intr = frame.intrinsics
    area = float(np.sum((depth / intr.fx) * (depth / intr.fy)))
    return Sliver(int(depth.size), area, points.mean(axis=0))


@dataclass(frozen=True)
class CoverOffset:
    """What shows of a hidden marker of side ``side_m`` near where it is: the sliver's width
    (its area over the side), the direction in the table plane from the marker's centre
    toward the sliver, the way the marker lying on it must move to cover it (None when
    nothing shows), and how many pixels show."""

    width_m: float
    direction: np.ndarray | None
    pixels: int

    def lower_bound_m(self) -> float:
        """The least offset of the lying marker that uncovers this much (see the module)."""
        return self.width_m / np.sqrt(2.0)


def cover_offset(frame: Frame, hidden_colour: str, hidden_xy: np.ndarray,
                 side_m: float) -> CoverOffset:
    """What shows of the marker of ``hidden_colour`` whose centre lies at ``hidden_xy``, within
    1.5 sides of it."""
    sliver = uncovered(frame, hidden_colour, hidden_xy, 1.5 * side_m)
    if sliver is None:
        return CoverOffset(0.0, None, 0)
    towards = sliver.centroid[:2] - np.asarray(hidden_xy)[:2]
    norm = float(np.linalg.norm(towards))
    direction = towards / norm if norm > 1e-6 else None
    return CoverOffset(sliver.area_m2 / side_m, direction, sliver.pixels)
