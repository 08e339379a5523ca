"""Corner markers: colour centroids, 3D from depth, stale when hidden or partly covered."""

import numpy as np

from paperhand.palette import RGB
from paperhand.perception.corners import CornerTracker, find_markers
from paperhand.robots.interface import CameraIntrinsics, Frame, Pose

DOWN = np.array([0.0, 1.0, 0.0, 0.0])
"""Optical frame looking straight down: 180° about x (z forward = -z of the base)."""


def _frame(squares: dict[str, tuple[int, int, int]], time_s: float = 0.0) -> Frame:
    rgb = np.full((120, 160, 3), 230, np.uint8)
    for colour, (u, v, size) in squares.items():
        rgb[v : v + size, u : u + size] = (np.array(RGB[colour]) * 255).astype(np.uint8)
    depth = np.full((120, 160), 0.5, np.float32)
    intr = CameraIntrinsics(160, 120, 200.0, 200.0, 80.0, 60.0, Pose(np.array([0, 0, 0.5]), DOWN))
    return Frame("overhead", time_s, rgb, intr, depth)


def test_centroid_and_depth_give_the_marker_position():
    found = find_markers(_frame({"orange": (90, 70, 10)}), {"orange"})
    u, v = found["orange"].centroid_px
    assert abs(u - 94.5) < 0.01 and abs(v - 74.5) < 0.01
    x, y, z = found["orange"].position
    assert abs(x - (94.5 - 80) / 200 * 0.5) < 1e-6
    assert abs(y + (74.5 - 60) / 200 * 0.5) < 1e-6 and abs(z) < 1e-6


def test_hidden_marker_keeps_its_last_position_marked_stale():
    tracker = CornerTracker({"A": "orange", "C": "yellow"})
    first = tracker.update(_frame({"orange": (20, 20, 10), "yellow": (100, 80, 10)}, 0.0))
    assert not first["A"].stale and not first["C"].stale
    later = tracker.update(_frame({"yellow": (60, 50, 10)}, 1.0))
    assert later["A"].stale and later["A"].time_s == 0.0
    assert np.allclose(later["A"].position, first["A"].position)
    assert not later["C"].stale and later["C"].time_s == 1.0


def test_partly_covered_marker_counts_as_hidden():
    tracker = CornerTracker({"A": "orange"})
    tracker.update(_frame({"orange": (20, 20, 10)}))
    assert tracker.update(_frame({"orange": (20, 20, 5)}, 1.0))["A"].stale


def test_the_last_whole_sighting_is_kept_with_its_frame():
    tracker = CornerTracker({"A": "orange"})
    whole = _frame({"orange": (20, 20, 10)})
    tracker.update(whole)
    later = tracker.update(_frame({"orange": (20, 20, 8)}, 1.0))  # 64 %: seen, not whole
    assert not later["A"].stale and later["A"].time_s == 1.0
    assert tracker.whole["A"].frame is whole and tracker.whole["A"].estimate.time_s == 0.0
    assert tracker.shown["A"] == 0.64
