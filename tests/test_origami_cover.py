"""A marker lying on the one it should cover: the uncovered sliver says how far off it is and
which way to move it."""

import numpy as np
import pytest
from doubles import ScriptedHandArm

from paperhand.behaviours.conditions.coincide import Coincide, CoincideParams
from paperhand.behaviours.context import RunContext
from paperhand.behaviours.origami_vision import look
from paperhand.palette import RGB
from paperhand.perception.uncovered import cover_offset, footprint_excess
from paperhand.robots.interface import CameraIntrinsics, Frame, Pose
from paperhand.sheet import SheetSpec

DOWN = np.array([0.0, 1.0, 0.0, 0.0])
SIDE_M = 0.02
M_PER_PX = 0.5 / 200  # camera 0.5 m above the table, focal length 200 px


def _frame(offset_px: tuple[int, int]) -> tuple[Frame, np.ndarray]:
    """A yellow square lying on an orange one of the same size, shifted by ``offset_px``
    (columns, rows); returns the frame and the yellow square's centre in the base frame."""
    w, h = 160, 120
    rgb = np.full((h, w, 3), 235, np.uint8)
    side = round(SIDE_M / M_PER_PX)
    top, left = 50, 70
    rgb[top : top + side, left : left + side] = np.array(RGB["orange"]) * 255
    du, dv = offset_px
    rgb[top + dv : top + dv + side, left + du : left + du + side] = np.array(RGB["yellow"]) * 255
    intr = CameraIntrinsics(w, h, 200.0, 200.0, w / 2, h / 2, Pose(np.array([0, 0, 0.5]), DOWN))
    frame = Frame("overhead", 0.0, rgb, intr, np.full((h, w), 0.5, np.float32))
    centre_u, centre_v = left + du + (side - 1) / 2, top + dv + (side - 1) / 2
    return frame, np.array([(centre_u - w / 2) * M_PER_PX, -(centre_v - h / 2) * M_PER_PX])


@pytest.mark.parametrize("offset_px", [(2, 0), (0, -3), (-1, 0)])
def test_the_sliver_gives_the_offset_and_the_way_to_cover_it(offset_px):
    frame, lying = _frame(offset_px)
    found = cover_offset(frame, "orange", lying, SIDE_M)
    offset_m = np.array(offset_px) * M_PER_PX * [1, -1]  # image rows run against base y
    assert found.width_m == pytest.approx(np.linalg.norm(offset_m), abs=0.2 * M_PER_PX)
    assert found.direction is not None
    assert found.direction @ (-offset_m / np.linalg.norm(offset_m)) > 0.95


def test_a_covered_marker_shows_nothing():
    frame, lying = _frame((0, 0))
    found = cover_offset(frame, "orange", lying, SIDE_M)
    assert found.width_m == 0.0 and found.direction is None


def _showing_through(frame: Frame, offset_px: tuple[int, int]) -> Frame:
    """Orange drawn inside the yellow square of ``_frame(offset_px)``, as where the two layers
    press into each other the renderer shows the lower one through the upper one."""
    top, left = 50 + offset_px[1], 70 + offset_px[0]
    for k in range(3):  # the square is 8 px a side
        frame.rgb[top + 2 + k, left + 2 : left + 3 + 2 * k] = np.array(RGB["orange"]) * 255
    return frame


@pytest.mark.parametrize("offset_px", [(0, 0), (2, 0), (0, -3)])
def test_the_target_showing_through_the_lying_marker_is_not_uncovered(offset_px):
    frame, lying = _frame(offset_px)
    expected = np.linalg.norm(offset_px) * M_PER_PX
    frame = _showing_through(frame, offset_px)
    found = cover_offset(frame, "orange", lying, SIDE_M, lying_colour="yellow")
    assert found.width_m == pytest.approx(expected, abs=0.2 * M_PER_PX)
    assert cover_offset(frame, "orange", lying, SIDE_M).width_m > expected + M_PER_PX


def test_marker_colour_elsewhere_in_the_image_is_not_counted():
    frame, lying = _frame((0, 0))
    frame.rgb[5:15, 5:15] = np.array(RGB["orange"]) * 255  # 19 cm away
    assert cover_offset(frame, "orange", lying, SIDE_M).width_m == 0.0


class _Camera(ScriptedHandArm):
    """A dual-arm stand-in whose camera shows prepared frames, one per look."""

    def __init__(self, frames: list[Frame]) -> None:
        super().__init__()
        self.frames = frames

    @property
    def name(self) -> str:
        return "dual-arm"

    def camera_frame(self, camera: str) -> Frame:
        return self.frames.pop(0)


def _coincide(frames: list[Frame], in_plane: bool = True) -> tuple[bool, str]:
    context = RunContext(robot=_Camera(frames), sheet=SheetSpec.square())
    params = CoincideParams(points=("C", "A"), within_mm=3, in_plane=in_plane)
    node = Coincide("coincide", params)
    node.setup(context=context)
    for _ in frames[:-1]:
        look(context)  # earlier looks: A seen before the flap covered it
    return node.evaluate()


def _a_alone() -> Frame:
    """A seen before the flap covered it; C's marker elsewhere."""
    frame, _ = _frame((0, 0))
    frame.rgb[:] = 235
    frame.rgb[50:58, 70:78] = np.array(RGB["orange"]) * 255
    frame.rgb[10:18, 10:18] = np.array(RGB["yellow"]) * 255
    return frame


def test_coincide_measures_a_covered_marker_by_what_still_shows_of_it():
    holds, message = _coincide([_a_alone(), _frame((2, 0))[0]])  # C on A, 2 px (5 mm) off
    assert not holds and "5.00 mm" in message and "uncovered part of A's marker" in message
    holds, message = _coincide([_a_alone(), _frame((0, 0))[0]])
    assert holds and "0.00 mm" in message


def test_coincide_finds_the_lying_marker_under_a_finger_by_what_shows_of_it():
    covered, _ = _frame((2, 0))
    covered.rgb[50:54, 72:80] = 150  # a grey fingertip over half of C's marker: C is stale too
    holds, message = _coincide([_a_alone(), covered])
    assert not holds and "5.00 mm" in message and "uncovered part of A's marker" in message


def test_coincide_out_of_the_plane_sees_a_corner_standing_up_over_its_target():
    standing, _ = _frame((0, 0))
    standing.depth[50:58, 70:78] = 0.48  # C's marker right over A's, 20 mm up
    holds, message = _coincide([_a_alone(), standing], in_plane=False)
    assert not holds and "20.00 mm" in message and "+20.0 mm in height" in message
    holds, message = _coincide([_a_alone(), standing])
    assert holds and "0.00 mm" in message


def test_coincide_counts_no_height_for_a_corner_last_seen_coming_down_onto_its_target():
    coming_down, _ = _frame((0, 0))
    coming_down.rgb[50:58, 70:78] = np.array(RGB["yellow"]) * 255  # A hidden under C
    coming_down.depth[50:58, 70:78] = 0.494  # C 6 mm up, on its way down
    landed, _ = _frame((0, 0))
    landed.rgb[50:58, 70:78] = np.array(RGB["orange"]) * 255  # A shows through C: C stale
    holds, message = _coincide([_a_alone(), coming_down, landed], in_plane=False)
    assert holds and "0.00 mm" in message and "-6.0 mm in height, not counted" in message


def test_coincide_is_not_fooled_by_the_target_showing_through_at_the_lying_marker_edge():
    covering, lying = _frame((0, 0))
    covering.rgb[50:58, 75:78] = np.array(RGB["orange"]) * 255  # C's right 3 columns show A
    assert cover_offset(covering, "orange", lying, SIDE_M, "yellow").width_m > 2 * M_PER_PX
    holds, message = _coincide([_a_alone(), covering])
    assert holds and "0.00 mm" in message


@pytest.mark.parametrize("offset_px", [(2, 1), (-1, -2), (3, 0)])
def test_the_joint_footprint_gives_an_offset_in_both_directions(offset_px):
    frame, lying = _frame(offset_px)
    expected = np.linalg.norm(offset_px) * M_PER_PX
    assert footprint_excess(frame, "orange", "yellow", lying, SIDE_M) == pytest.approx(expected)
