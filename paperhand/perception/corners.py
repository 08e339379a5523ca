"""Coloured corner markers: 2D centroids from colour, 3D positions from depth, stale tracking.

Camera convention: ``CameraIntrinsics.pose`` is the optical frame in the robot base frame,
OpenCV style (x right, y down, z along the optical axis); depth is metres along z.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import cv2
import numpy as np

from paperhand.perception.colours import PALETTE, ColourRange
from paperhand.robots.interface import CameraIntrinsics, Frame

MIN_PIXELS = 10
"""Fewer marker pixels than this and the marker counts as hidden."""
PARTIAL = 0.6
"""A marker showing less than this fraction of its largest area so far counts as hidden:
a partly covered marker would give a biased centroid."""
WHOLE = 0.9
"""A marker showing at least this fraction of its largest area so far is seen whole: its
centroid is where its square is, to a fraction of a millimetre."""


@dataclass(frozen=True)
class MarkerSighting:
    centroid_px: tuple[float, float]
    pixels: int
    position: np.ndarray | None
    """3D position in the base frame (m), None without a depth image."""


@dataclass(frozen=True)
class CornerEstimate:
    """The latest measurement of one named point; ``stale`` when it is the kept last one."""

    name: str
    centroid_px: tuple[float, float]
    position: np.ndarray
    time_s: float
    stale: bool


def colour_mask(hsv: np.ndarray, colour: ColourRange) -> np.ndarray:
    (h0, h1), (s0, s1), (v0, v1) = colour.hue, colour.saturation, colour.value
    if h0 <= h1:
        return cv2.inRange(hsv, (h0, s0, v0), (h1, s1, v1))
    low = cv2.inRange(hsv, (0, s0, v0), (h1, s1, v1))
    return low | cv2.inRange(hsv, (h0, s0, v0), (179, s1, v1))


def rotation_from_quaternion(q: np.ndarray) -> np.ndarray:
    w, x, y, z = q / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def deproject(
    u: float | np.ndarray, v: float | np.ndarray, depth_m: float | np.ndarray,
    intr: CameraIntrinsics,
) -> np.ndarray:
    """Pixel (u, v) at a depth along the optical axis -> point in the base frame; arrays of
    pixels give an (N, 3) array of points."""
    ray = np.stack([(u - intr.cx) / intr.fx, (v - intr.cy) / intr.fy, np.ones_like(depth_m)])
    rotation = rotation_from_quaternion(intr.pose.quaternion)
    return intr.pose.position + np.einsum("ij,j...->...i", rotation, ray * depth_m)


def find_markers(frame: Frame, colours: set[str]) -> dict[str, MarkerSighting]:
    """The largest blob of each colour, its centroid and (with depth) its 3D centre."""
    hsv = cv2.cvtColor(frame.rgb, cv2.COLOR_RGB2HSV)
    found: dict[str, MarkerSighting] = {}
    for name in sorted(colours):
        mask = colour_mask(hsv, PALETTE[name])
        count, labels, stats, centroids = cv2.connectedComponentsWithStats(mask, connectivity=8)
        if count < 2:
            continue
        best = 1 + int(np.argmax(stats[1:, cv2.CC_STAT_AREA]))
        pixels = int(stats[best, cv2.CC_STAT_AREA])
        if pixels < MIN_PIXELS:
            continue
        u, v = (float(c) for c in centroids[best])
        position = None
        if frame.depth is not None:
            depth = float(np.median(frame.depth[labels == best]))
            position = deproject(u, v, depth, frame.intrinsics)
        found[name] = MarkerSighting((u, v), pixels, position)
    return found


@dataclass(frozen=True)
class WholeSighting:
    """A point's marker seen whole: where, and the frame it was seen in (what else showed)."""

    estimate: CornerEstimate
    frame: Frame


class CornerTracker:
    """Tracks named sheet points by their marker colours; hidden ones keep their last value."""

    def __init__(self, markers: Mapping[str, str]) -> None:
        self.markers = dict(markers)
        self.estimates: dict[str, CornerEstimate] = {}
        self.largest_px: dict[str, int] = {}
        self.frame: Frame | None = None
        """The frame of the last update."""
        self.whole: dict[str, WholeSighting] = {}
        """Each point's last sighting with its marker whole (:data:`WHOLE`)."""
        self.shown: dict[str, float] = {}
        """How much of each point's marker shows in the last frame, of the most it ever did."""

    def update(self, frame: Frame) -> dict[str, CornerEstimate]:
        self.frame = frame
        sightings = find_markers(frame, set(self.markers.values()))
        for point, colour in self.markers.items():
            seen = sightings.get(colour)
            self.shown[point] = 0.0
            if seen is not None:
                self.largest_px[point] = max(self.largest_px.get(point, 0), seen.pixels)
                self.shown[point] = seen.pixels / self.largest_px[point]
                if self.shown[point] < PARTIAL:
                    seen = None
            if seen is not None and seen.position is not None:
                self.estimates[point] = CornerEstimate(
                    point, seen.centroid_px, seen.position, frame.time_s, stale=False
                )
                if self.shown[point] >= WHOLE:
                    self.whole[point] = WholeSighting(self.estimates[point], frame)
            elif point in self.estimates:
                last = self.estimates[point]
                self.estimates[point] = CornerEstimate(
                    point, last.centroid_px, last.position, last.time_s, stale=True
                )
        return dict(self.estimates)
