"""The fold judge (`coincide`) and `adjust_corners` on synthetic frames of the sheet folded C
onto A: they measure the corner against where its hidden target is now, and what they cannot
see is "cannot tell", a failure, never a pass."""

import numpy as np
import pytest
from folded_frames import PAPER, SHEET, FrameCamera, Placement, Scene, flat, folded, marker_rgb
from py_trees.common import Status

from paperhand.behaviours.conditions.coincide import Coincide, CoincideParams
from paperhand.behaviours.context import RunContext
from paperhand.behaviours.origami_vision import look
from paperhand.behaviours.primitives._fold import PINCH, fold_geometry
from paperhand.behaviours.primitives.adjust_corners import AdjustCorners, AdjustCornersParams
from paperhand.perception.corners import CornerTracker
from paperhand.robots.interface import Frame, Pose

PAST_A = (-15 / np.sqrt(2), -15 / np.sqrt(2))
"""C 15 mm beyond A along the diagonal: the flap's white paper covers all of A's marker."""


def _judge(scenes: list[Scene], in_plane: bool = True,
           within_mm: float = 3.0) -> tuple[bool, str, dict[str, float]]:
    frames: list[Frame] = [s.frame(float(i)) for i, s in enumerate(scenes)]
    context = RunContext(robot=FrameCamera(frames), sheet=SHEET)
    node = Coincide("coincide", CoincideParams(points=("C", "A"), within_mm=within_mm,
                                               in_plane=in_plane))
    node.setup(context=context)
    for _ in scenes[:-1]:
        look(context)
    holds, message = node.evaluate()
    return holds, message, context.signals


def _distance(message: str) -> float:
    return float(message.split(" mm")[0].split()[-1])


def test_c_exactly_on_its_hidden_target_passes_with_a_small_distance():
    holds, message, signals = _judge([flat(), folded()])
    assert holds and "A hidden, placed by B, D" in message
    assert signals["distance_CA_mm"] == pytest.approx(_distance(message), abs=0.01)
    assert _distance(message) < 1.0


@pytest.mark.parametrize("shift", [(3.0, 0.0), (0.0, 3.0), (-3.0, 0.0), (0.0, -3.0)])
def test_c_three_mm_off_reads_about_three_mm_with_or_without_a_sliver(shift):
    holds, message, _ = _judge([flat(), folded(off_mm=shift)], within_mm=5)
    assert holds and abs(_distance(message) - 3.0) < 1.0, message


def test_c_fifteen_mm_past_its_target_under_the_white_flap_fails():
    holds, message, _ = _judge([flat(), folded(off_mm=PAST_A)])
    assert not holds and abs(_distance(message) - 15.0) < 2.0, message


@pytest.mark.parametrize("covered_mm", [6.0, 12.0])
def test_a_finger_over_what_shows_of_a_and_over_part_of_c_fails(covered_mm):
    fold = folded(off_mm=(10.0, 0.0))  # A's outer half shows beside C's square
    left = -75.0 - 2.0
    right = -65.0 + covered_mm  # over A's sliver, then covered_mm of C's square
    fold.finger(((left + right) / 2, -65.0), (right - left, 26.0))
    holds, message, _ = _judge([flat(), fold])
    assert not holds, message
    assert "cannot tell: C's marker is covered" in message or _distance(message) > 8.0


def test_a_corner_last_seen_standing_up_and_off_then_hidden_cannot_be_told():
    standing = folded(off_mm=(10.0, 0.0), flap_up_mm=15.0)
    hidden = folded(off_mm=(10.0, 0.0)).finger((-55.0, -65.0), (24.0, 24.0))
    holds, message, _ = _judge([flat(), standing, hidden], in_plane=False)
    assert not holds and message.startswith("cannot tell: C's marker is covered"), message


def test_a_corner_standing_up_over_its_hidden_target_fails_out_of_the_plane():
    holds, message, _ = _judge([flat(), folded(flap_up_mm=15.0)], in_plane=False, within_mm=5)
    height_mm = float(message.split(" mm in height")[0].split("(")[-1])
    assert not holds and 11.0 < height_mm < 15.0, message  # C's marker centre: 13 mm up
    holds, message, _ = _judge([flat(), folded()], in_plane=False, within_mm=5)
    assert holds and _distance(message) < 1.0, message


def test_without_its_fixed_layer_a_hidden_target_cannot_be_told():
    fold = folded().finger((65.0, -65.0), (26.0, 26.0))  # over B
    holds, message, _ = _judge([flat(), fold])
    assert not holds
    assert message.startswith("cannot tell: A hidden and only D of its fixed layer (B, D) "
                              "visible"), message
    fold = folded().finger((65.0, -65.0), (26.0, 26.0)).finger((-65.0, 65.0), (26.0, 26.0))
    holds, message, _ = _judge([flat(), fold])
    assert not holds and "none of its fixed layer (B, D) visible" in message, message


def test_a_finger_over_a_fixed_marker_is_looked_around_or_leaves_it_out():
    fold = folded().finger((68.0, -72.0), (8.0, 8.0))  # over B's corner
    holds, message, _ = _judge([flat(), fold])
    assert holds and _distance(message) < 1.0, message
    fold = folded().finger((62.0, -68.0), (20.0, 20.0))  # over most of it
    holds, message, _ = _judge([flat(), fold])
    assert not holds and "only D of its fixed layer" in message, message


def test_the_hidden_target_moves_with_its_layer_not_with_its_last_sighting():
    slid = Placement(origin_mm=(-71.0, -78.0), angle_deg=2.0)
    holds, message, _ = _judge([flat(), folded(slid)])
    assert holds and _distance(message) < 1.0, message
    at_last_sighting = Placement().point_mm("A") - slid.point_mm("A")
    holds, message, _ = _judge([flat(), folded(slid, off_mm=tuple(at_last_sighting))])
    assert not holds
    assert abs(_distance(message) - np.linalg.norm(at_last_sighting)) < 1.0, message


def test_markers_on_the_crease_count_by_their_fixed_half():
    turned_up = folded(flap=False)  # B and D show their fixed halves only, A whole
    for before in (flat(), turned_up):
        for shift in ((0.0, 0.0), (3.0, 0.0)):
            holds, message, _ = _judge([before, folded(off_mm=shift)], within_mm=5)
            assert holds and abs(_distance(message) - np.hypot(*shift)) < 1.0, message


def test_a_target_never_seen_whole_cannot_be_told():
    holds, message, _ = _judge([folded()])
    assert not holds and message.startswith("cannot tell: never saw A"), message


class _PinchedFlap(FrameCamera):
    """The sheet folded with its corner C held by the pinch, wherever the pinch is sent: the
    camera draws the flap with C under the pinch and the pinching fingertip over C's corner."""

    def __init__(self, pinch_mm: tuple[float, float], height_mm: float, place: Placement) -> None:
        super().__init__([])
        self.at = {PINCH: np.array([*pinch_mm, height_mm]) / 1000.0}
        self.place = place

    def fingertip_pose(self, fingertip: str) -> Pose:
        return Pose(self.at.get(fingertip, np.zeros(3)).copy())

    def set_fingertip_target(self, fingertip: str, position: np.ndarray) -> None:
        self.at[fingertip] = np.asarray(position, float).copy()

    def camera_frame(self, camera: str) -> Frame:
        pinch_mm = self.at[PINCH] * 1000.0
        off = tuple(pinch_mm[:2] - self.place(np.zeros(2)) * 1000.0)
        scene = folded(self.place, off_mm=off, flap_up_mm=max(pinch_mm[2], 0.0))
        return scene.finger(tuple(pinch_mm[:2] + 3.0), (8.0, 8.0), pinch_mm[2] + 10.0).frame(
            self.time_s)


def _adjust(start_mm: tuple[float, float], place: Placement) -> tuple[Status, str, np.ndarray]:
    """adjust_corners from C ``start_mm`` off A, on a sheet whose fixed layer lies at
    ``place`` (A was last seen with the sheet where it was at first); how far C ends off A."""
    corner = place(np.zeros(2))
    robot = _PinchedFlap(tuple(corner * 1000.0 + start_mm), 6.0, place)
    context = RunContext(robot=robot, sheet=SHEET)
    seen = CornerTracker(SHEET.markers)
    context.memory["corners"] = seen
    context.memory["fold"] = fold_geometry(seen.update(flat().frame()), "C", "A")
    node = AdjustCorners("adjust_corners", AdjustCornersParams(bring="C", onto="A"))
    node.setup(context=context)
    status = Status.RUNNING
    for _ in range(4000):
        node.tick_once()
        status = node.status
        if status != Status.RUNNING:
            break
        robot.advance()
    return status, node.feedback_message, (robot.at[PINCH][:2] - corner) * 1000.0


@pytest.mark.parametrize("start", [PAST_A, (8.0, 5.0)])
def test_adjust_corners_brings_the_corner_onto_its_hidden_target_from_past_it_or_short(start):
    slid = Placement((-71.0, -78.0), 2.0)  # since A was last seen
    status, message, off_mm = _adjust(start, slid)
    assert status == Status.SUCCESS, message
    assert np.linalg.norm(off_mm) < 1.5, (off_mm, message)


def test_what_no_fold_explains_cannot_be_told():
    fold = folded()
    fold.add(np.array([[0.040, -0.070], [0.050, -0.070], [0.050, -0.060], [0.040, -0.060]]),
             0.0003, marker_rgb("B"))  # a green scrap on the sheet beside B
    holds, message, signals = _judge([flat(), fold])
    assert not holds and "no fold explains what shows of B's marker" in message, message
    assert "distance_CA_mm" not in signals


@pytest.mark.parametrize("loop_mm", [1.0, 2.0])
def test_an_unpressed_fold_with_c_on_a_passes(loop_mm):
    holds, message, _ = _judge([flat(), folded(loop_mm=loop_mm)])
    assert holds and _distance(message) < 1.5, message


@pytest.mark.parametrize("loop_mm", [2.0, 5.0])
def test_an_unpressed_fold_with_c_fifteen_mm_past_a_fails(loop_mm):
    holds, message, _ = _judge([flat(), folded(off_mm=PAST_A, loop_mm=loop_mm)], within_mm=5)
    assert not holds, message


def test_a_sheet_that_slid_farther_than_a_fit_reaches_is_fitted_from_where_its_markers_show():
    slid = Placement(origin_mm=(-35.0, -75.0), angle_deg=3.0)  # 40 mm since A was last seen
    holds, message, _ = _judge([flat(), folded(slid)])
    assert holds and _distance(message) < 1.0, message
    holds, message, _ = _judge([flat(), folded(slid, off_mm=(6.0, 0.0))], within_mm=3)
    assert not holds and abs(_distance(message) - 6.0) < 1.5, message


@pytest.mark.parametrize(("cover", "said"), [
    ("finger", "a finger?"), ("paper", "nothing stands over it: the paper itself"),
])
def test_a_covered_corner_says_what_covers_it(cover, said):
    hidden = folded()
    if cover == "finger":
        hidden.finger((-65.0, -65.0), (24.0, 24.0), height_mm=20.0)
    else:
        box = np.array([[-77.0, -77.0], [-53.0, -77.0], [-53.0, -53.0], [-77.0, -53.0]]) / 1000
        hidden.add(box, 0.0008, PAPER)
    holds, message, _ = _judge([flat(), folded(), hidden])  # C last seen lying on A
    assert not holds and message.startswith("cannot tell: C's marker is covered"), message
    assert said in message, message
