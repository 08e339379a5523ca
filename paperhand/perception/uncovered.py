"""What shows of a marker that another layer should cover: the uncovered sliver of a target.

When a folded corner lies exactly on its target corner, the flap's marker hides the target's
marker completely. Any offset uncovers a sliver of the target's colour beside the flap, on the
side the flap must still move to; its area over the marker's side is the offset's size. This
is a cleaner signal than comparing two centroids, since a finger over part of the moving
marker shifts its centroid, and the hidden target's centroid can only be its last sighting.

The target's colour inside the lying marker's outline is not uncovered: the offset uncovers
only what lies beside it. In simulation it shows there where the two layers press into each
other a fraction of a millimetre and the renderer draws the lower one through the upper one
(measured: 88 mm² of a hidden marker inside the one lying on it, 0.2 mm off by ground truth).

Where the show-through reaches the lying marker's edge, it eats into the outline itself and
looks like a sliver beside it (seed 1: a 5 mm strip, 0.13 mm off by ground truth). The sliver
still gives the way to move (:func:`cover_offset`); how far off the two are, to judge a fold,
comes from their joint footprint (:func:`footprint_excess`): two markers of one size cover
one marker's square when they coincide and a longer rectangle when they do not, whichever
colour the renderer or a finger shows inside it.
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


def _near(frame: Frame, colour: str, near_xy: np.ndarray, radius_m: float) -> tuple[
    np.ndarray, np.ndarray, np.ndarray, np.ndarray
]:
    """Rows, columns, depths and 3D points of the pixels of ``colour`` whose 3D points lie
    within ``radius_m`` of ``near_xy`` in the table plane."""
    if frame.depth is None:
        raise ValueError(f"camera {frame.camera!r} gives no depth image")
    mask = colour_mask(cv2.cvtColor(frame.rgb, cv2.COLOR_RGB2HSV), PALETTE[colour])
    rows, cols = np.nonzero(mask)
    depth = frame.depth[rows, cols].astype(float)
    points = deproject(cols, rows, depth, frame.intrinsics).reshape(-1, 3)
    near = np.linalg.norm(points[:, :2] - np.asarray(near_xy)[:2], axis=1) <= radius_m
    return rows[near], cols[near], depth[near], points[near]


def outline(frame: Frame, colour: str, near_xy: np.ndarray, radius_m: float) -> np.ndarray:
    """A mask of the image inside the convex outline of ``colour``'s pixels near ``near_xy``
    (all False where none show)."""
    rows, cols, _, _ = _near(frame, colour, near_xy, radius_m)
    inside = np.zeros(frame.rgb.shape[:2], np.uint8)
    if rows.size:
        hull = cv2.convexHull(np.stack([cols, rows], axis=1).astype(np.int32))
        cv2.fillConvexPoly(inside, hull, 1)
    return inside.astype(bool)


def uncovered(
    frame: Frame, colour: str, near_xy: np.ndarray, radius_m: float,
    excluded: np.ndarray | None = None,
) -> Sliver | None:
    """The pixels of ``colour`` whose 3D points lie within ``radius_m`` of ``near_xy`` in the
    table plane, less those in the ``excluded`` mask; None when there are none. Needs a depth
    image."""
    rows, cols, depth, points = _near(frame, colour, near_xy, radius_m)
    if excluded is not None:
        keep = ~excluded[rows, cols]
        depth, points = depth[keep], points[keep]
    if depth.size == 0:
        return None
    intr = frame.intrinsics
    area = float(np.sum((depth / intr.fx) * (depth / intr.fy)))
    return Sliver(int(depth.size), area, points.mean(axis=0))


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
    frame: Frame, hidden_colour: str, lying_xy: np.ndarray, side_m: float,
    lying_colour: str | None = None,
) -> CoverOffset:
    """The offset of the marker of ``lying_colour`` lying at ``lying_xy`` from the hidden one
    under it, from what shows of the hidden one beside the lying marker's outline (anywhere
    near, when the lying colour is not given)."""
    radius_m = 1.5 * side_m
    lying = None if lying_colour is None else outline(frame, lying_colour, lying_xy, radius_m)
    sliver = uncovered(frame, hidden_colour, lying_xy, radius_m, excluded=lying)
    if sliver is None:
        return CoverOffset(0.0, None, 0)
    towards = sliver.centroid[:2] - np.asarray(lying_xy)[:2]
    norm = float(np.linalg.norm(towards))
    direction = towards / norm if norm > 1e-6 else None
    return CoverOffset(sliver.area_m2 / side_m, direction, sliver.pixels)


def footprint_excess(
    frame: Frame, hidden_colour: str, lying_colour: str, lying_xy: np.ndarray, side_m: float
) -> float:
    """How far (m) the joint footprint of the lying marker and the hidden one under it reaches
    beyond one marker's square, along the lying marker's sides (0 when nothing shows). Both
    colours' pixels near ``lying_xy`` count; their extent along each side, in whole pixels,
    less the side, makes the two components of the offset."""
    radius_m = 1.5 * side_m
    found = [_near(frame, c, lying_xy, radius_m) for c in (lying_colour, hidden_colour)]
    if found[0][0].size == 0:
        return 0.0
    pixels = [np.stack([cols, rows], axis=1).astype(np.float32) for rows, cols, _, _ in found]
    _, _, angle = cv2.minAreaRect(pixels[0])
    theta = np.radians(angle)
    sides = np.array([[np.cos(theta), np.sin(theta)], [-np.sin(theta), np.cos(theta)]])
    spans = np.ptp(np.concatenate(pixels) @ sides.T, axis=0) + 1.0
    depth = np.concatenate([d for _, _, d, _ in found])
    metres_per_px = float(np.median(depth)) / frame.intrinsics.fx
    excess = np.clip(spans * metres_per_px - side_m, 0.0, None)
    return float(np.hypot(*excess))
