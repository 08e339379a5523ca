"""What shows of a marker that another one lies on: the uncovered sliver says at least how far
off the lying one is, and which way to move it."""

import numpy as np
import pytest

from paperhand.palette import RGB
from paperhand.perception.uncovered import cover_offset
from paperhand.robots.interface import CameraIntrinsics, Frame, Pose

DOWN = np.array([0.0, 1.0, 0.0, 0.0])
SIDE_M = 0.02
M_PER_PX = 0.5 / 200  # camera 0.5 m above the table, focal length 200 px


def _frame(offset_px: tuple[int, int]) -> tuple[Frame, np.ndarray]:
    """A yellow square lying on an orange one of the same size, shifted by ``offset_px``
    (columns, rows); returns the frame and the orange square's centre in the base frame."""
    w, h = 160, 120
    rgb = np.full((h, w, 3), 235, np.uint8)
    side = round(SIDE_M / M_PER_PX)
    top, left = 50, 70
    rgb[top : top + side, left : left + side] = np.array(RGB["orange"]) * 255
    du, dv = offset_px
    rgb[top + dv : top + dv + side, left + du : left + du + side] = np.array(RGB["yellow"]) * 255
    intr = CameraIntrinsics(w, h, 200.0, 200.0, w / 2, h / 2, Pose(np.array([0, 0, 0.5]), DOWN))
    frame = Frame("overhead", 0.0, rgb, intr, np.full((h, w), 0.5, np.float32))
    centre_u, centre_v = left + (side - 1) / 2, top + (side - 1) / 2
    return frame, np.array([(centre_u - w / 2) * M_PER_PX, -(centre_v - h / 2) * M_PER_PX])


@pytest.mark.parametrize("offset_px", [(2, 0), (0, -3), (-1, 0)])
def test_the_sliver_gives_the_offset_along_a_side_and_the_way_to_cover_it(offset_px):
    frame, hidden = _frame(offset_px)
    found = cover_offset(frame, "orange", hidden, SIDE_M)
    offset_m = np.array(offset_px) * M_PER_PX * [1, -1]  # image rows run against base y
    assert found.width_m == pytest.approx(np.linalg.norm(offset_m), abs=0.2 * M_PER_PX)
    assert found.direction is not None
    assert found.direction @ (-offset_m / np.linalg.norm(offset_m)) > 0.95


@pytest.mark.parametrize("offset_px", [(2, 2), (1, -3), (3, 1)])
def test_the_sliver_bounds_a_diagonal_offset_from_below(offset_px):
    frame, hidden = _frame(offset_px)
    found = cover_offset(frame, "orange", hidden, SIDE_M)
    offset_m = float(np.linalg.norm(offset_px)) * M_PER_PX
    assert found.lower_bound_m() <= offset_m + 1e-9 < found.width_m


def test_a_covered_marker_shows_nothing():
    frame, hidden = _frame((0, 0))
    found = cover_offset(frame, "orange", hidden, SIDE_M)
    assert found.width_m == 0.0 and found.direction is None


def test_marker_colour_elsewhere_in_the_image_is_not_counted():
    frame, hidden = _frame((0, 0))
    frame.rgb[5:15, 5:15] = np.array(RGB["orange"]) * 255  # 19 cm away
    assert cover_offset(frame, "orange", hidden, SIDE_M).width_m == 0.0
