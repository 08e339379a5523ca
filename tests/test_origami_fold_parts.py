"""Pieces the fold primitives stand on: surface heights from depth, the way out from between
two layers, an arm that holds still while one of its fingers moves, the pins seated again one
at a time, the corner laid down before the pins leave together, and the pinning hand's reach to
the flap's corner."""

import numpy as np
import pytest
from doubles import ScriptedHandArm

from paperhand.behaviours.context import RunContext
from paperhand.behaviours.primitives import apply_fold
from paperhand.behaviours.primitives._fold import (
    CORNER_HOLD,
    HOLD,
    PRESS,
    SECOND_HOLD,
    FoldGeometry,
)
from paperhand.behaviours.primitives.apply_fold import CONTACT_HEIGHT_M, ApplyFold, ApplyFoldParams
from paperhand.perception.surface import heights_above
from paperhand.robots.interface import CameraIntrinsics, Frame, ImpedanceSetpoint, Pose
from paperhand.sheet import SheetSpec
from paperhand.world.origami import OrigamiParams, build

DOWN = np.array([0.0, 1.0, 0.0, 0.0])


def _depth_frame(depth: np.ndarray) -> Frame:
    h, w = depth.shape
    intr = CameraIntrinsics(w, h, 200.0, 200.0, w / 2, h / 2, Pose(np.array([0, 0, 0.5]), DOWN))
    return Frame("overhead", 0.0, np.zeros((h, w, 3), np.uint8), intr, depth)


def test_heights_above_reads_the_highest_surface_over_a_table_point():
    depth = np.full((120, 160), 0.5, np.float32)
    depth[50:70, 100:120] = 0.45  # a 5 cm block right of the centre (camera x = base x)
    frame = _depth_frame(depth)
    inside = ((110 - 80) / 200 * 0.5, -(60 - 60) / 200 * 0.5)
    heights = heights_above(frame, np.array([[0.0, 0.0], inside, [5.0, 5.0]]))
    assert abs(heights[0]) < 1e-6
    assert abs(heights[1] - 0.05) < 1e-3
    assert np.isnan(heights[2])


def _diagonal_fold() -> FoldGeometry:
    """C (0.075, 0.075) onto A (-0.075, -0.075) of a 15 cm square centred on the origin."""
    toward = np.array([1.0, 1.0]) / np.sqrt(2)
    outline = np.array([[-0.075, -0.075], [0.075, -0.075], [0.075, 0.075], [-0.075, 0.075]])
    return FoldGeometry(
        mid=np.zeros(2), toward=toward, along=np.array([-toward[1], toward[0]]),
        reach_m=0.106, bring_corner=np.r_[outline[2], 0.0], onto_corner=np.r_[outline[0], 0.0],
        onto_marker=np.array([-0.065, -0.065, 0.0]), table_z=0.0, outline=outline,
    )


def test_a_finger_near_a_corner_leaves_across_the_nearest_edge():
    geometry = _diagonal_fold()
    normal, distance = geometry.exit_direction(np.array([-0.060, -0.070, 0.006]))
    assert np.allclose(normal, [0.0, -1.0]) and abs(distance - 0.005) < 1e-9
    out = geometry.way_out(np.array([-0.060, -0.070, 0.006]))
    assert np.allclose(out, [0.0, -0.020, 0.0])


def test_holders_by_the_crease_leave_across_two_edges_away_from_it():
    geometry = _diagonal_fold()
    holders = [geometry.point(-0.030, side * 0.015, 0.006) for side in (1.0, -1.0)]
    outs = [geometry.way_out(h) for h in holders]
    to_edge = (0.075 * np.sqrt(2) - 0.030 - 0.015) / np.sqrt(2)  # AB and AD run at 45°
    assert all(float(o[:2] @ geometry.toward) < 0 for o in outs)
    assert float(outs[0][:2] @ geometry.along) > 0 > float(outs[1][:2] @ geometry.along)
    for hold, out in zip(holders, outs, strict=True):
        assert abs(np.linalg.norm(out) - (to_edge + 0.015)) < 1e-9
        assert max(abs(hold[:2] + out[:2])) > 0.075  # off the sheet


def test_a_held_wrist_stays_put_while_its_other_finger_moves():
    world = build(OrigamiParams(fold=("C", "A")), SheetSpec.square(), seed=1)
    robot = world.robot
    try:
        sliders = robot.joint_positions("left_arm").copy()
        robot.hold_wrist("m2", True)
        target = robot.fingertip_pose("m1").position + np.array([0.02, 0.0, -0.01])
        for _ in range(30):
            robot.set_fingertip_target("m1", target)
            robot.advance()
        assert np.abs(robot.joint_positions("left_arm") - sliders).max() < 1e-3
        assert np.linalg.norm(robot.fingertip_pose("m1").position - target) < 0.003
        robot.hold_wrist("m2", False)
        for _ in range(30):
            robot.set_fingertip_target("m1", target)
            robot.advance()
        assert np.abs(robot.joint_positions("left_arm") - sliders).max() > 1e-3
    finally:
        world.close()



def _across_the_fold(paper_to_px: int, hand_from_px: int | None = None) -> Frame:
    """A frame across which paper (bright, on the table) reaches column ``paper_to_px``; the
    table is dark; a hand (dark, 5 cm up) covers the columns from ``hand_from_px``."""
    h, w = 40, 160
    rgb = np.full((h, w, 3), 60, np.uint8)
    rgb[:, :paper_to_px] = 235
    depth = np.full((h, w), 0.5, np.float32)
    if hand_from_px is not None:
        rgb[:, hand_from_px:] = 140
        depth[:, hand_from_px:] = 0.45
    intr = CameraIntrinsics(w, h, 200.0, 200.0, 80.0, 20.0, Pose(np.array([0, 0, 0.5]), DOWN))
    return Frame("overhead", 0.0, rgb, intr, depth)


def test_outer_edge_is_where_the_paper_gives_way_to_the_table():
    from paperhand.perception.fold_edge import outer_edge

    # pixel u -> x = (u - 80) * 0.5 / 200 m: the paper ends at u = 119, x = 0.0975 m
    frame = _across_the_fold(paper_to_px=120)
    found = outer_edge(frame, np.array([0.05, 0.0]), np.array([1.0, 0.0]), 0.08, table_z=0.0)
    assert found == pytest.approx(0.0975 - 0.05, abs=0.0015)


@pytest.mark.parametrize("start_x, hand_from_px, why", [
    (0.05, 110, "a hand hides the way before the table shows"),
    (0.11, None, "the walk starts on the table, off the paper"),
])
def test_outer_edge_cannot_tell_through_a_hand_or_off_the_paper(start_x, hand_from_px, why):
    from paperhand.perception.fold_edge import outer_edge

    frame = _across_the_fold(paper_to_px=120, hand_from_px=hand_from_px)
    found = outer_edge(frame, np.array([start_x, 0.0]), np.array([1.0, 0.0]), 0.06, table_z=0.0)
    assert found is None, why


def test_sweeps_cover_the_crease_end_to_end_middle_first():
    node = ApplyFold("apply_fold", ApplyFoldParams(bring="C", onto="A"))
    positions = node._sweep_positions(_diagonal_fold())
    spacing = node.params.sweep_spacing_mm / 1000.0
    assert abs(positions[0]) <= spacing / 2 + 1e-9  # the one nearest the middle first
    assert np.all(np.diff(np.abs(positions)) > -1e-9)  # outward from the middle
    ends = 0.106 - 0.004  # end_margin_mm
    assert np.isclose(min(positions), -ends) and np.isclose(max(positions), ends)
    gaps = np.diff(sorted(positions))
    assert gaps.max() <= spacing + 1e-9 and np.allclose(gaps, gaps[0])


def test_the_pinning_hand_reaches_the_flap_corner_with_its_third_finger_held_still():
    geometry = _diagonal_fold()
    node = ApplyFold("apply_fold", ApplyFoldParams(bring="C", onto="A"))
    hover = np.r_[0.0, 0.0, 0.005]
    goals = node._pin_spots(geometry, node._on_fold(geometry, node.params.pin_mm) + hover)
    world = build(OrigamiParams(fold=("C", "A")), SheetSpec.square(), seed=1)
    robot = world.robot

    def reach(goals: dict[str, np.ndarray], seconds: float) -> None:
        starts = {t: robot.fingertip_pose(t).position.copy() for t in goals}
        steps = int(seconds / robot.decision_period_s)
        for i in range(steps + 50):
            s = min(i / steps, 1.0)
            for tip, goal in goals.items():
                robot.set_fingertip_target(tip, starts[tip] + (goal - starts[tip]) * s)
            robot.advance()

    try:
        robot.set_joint_targets("right_wrist", np.array([geometry.wrist_yaw, 0.0, 0.0]))
        reach({t: g + np.r_[0.0, 0.0, 0.06] for t, g in goals.items()}, 2.0)
        reach(goals, 1.0)
        pinned = {t: robot.fingertip_pose(t).position.copy() for t in goals}
        robot.hold_wrist(CORNER_HOLD, True)
        corner = node._on_fold(geometry, 10.0) + hover
        reach({CORNER_HOLD: corner + np.r_[0.0, 0.0, 0.03]}, 1.5)
        reach({CORNER_HOLD: corner}, 1.0)
        assert np.linalg.norm(robot.fingertip_pose(CORNER_HOLD).position - corner) < 0.003
        for tip, before in pinned.items():
            assert np.linalg.norm(robot.fingertip_pose(tip).position - before) < 0.001
    finally:
        world.close()


class _Fingertips(ScriptedHandArm):
    """Fingertips that are where they were last sent; records each command and setpoint."""

    def __init__(self, at: dict[str, np.ndarray]) -> None:
        super().__init__()
        self.at = {t: p.copy() for t, p in at.items()}
        self.commands: list[tuple[str, np.ndarray]] = []
        self.pressing: dict[str, ImpedanceSetpoint | None] = dict.fromkeys(at)

    def fingertip_pose(self, fingertip: str) -> Pose:
        return Pose(self.at[fingertip].copy())

    def set_fingertip_target(self, fingertip: str, position: np.ndarray) -> None:
        self.at[fingertip] = np.asarray(position, float).copy()
        self.commands.append((fingertip, self.at[fingertip]))

    def set_impedance(self, fingertip: str, setpoint: ImpedanceSetpoint | None) -> None:
        self.pressing[fingertip] = setpoint

    def release_fingertip(self, fingertip: str) -> None:
        self.commands.append((fingertip, np.full(3, np.nan)))

    def joint_positions(self, group: str | None = None) -> np.ndarray:
        """An arm's sliders: its hand 150 mm beyond its first active fingertip, away from the
        sheet's centre (each hand keeps its offset to its fingers)."""
        tips = {"left_arm": PRESS, "right_arm": HOLD}
        assert group in tips, group
        tip = self.at[tips[group]]
        away = tip[:2] / max(np.linalg.norm(tip[:2]), 1e-9)
        return np.r_[tip[:2] + 0.15 * away, tip[2] + 0.1]


def _pinned() -> tuple[ApplyFold, _Fingertips, FoldGeometry, np.ndarray]:
    """apply_fold on the diagonal fold with both pins on their spots and the nail above."""
    geometry = _diagonal_fold()
    node = ApplyFold("apply_fold", ApplyFoldParams(bring="C", onto="A"))
    pin = node._on_fold(geometry, node.params.pin_mm)
    robot = _Fingertips({**node._pin_spots(geometry, pin), PRESS: np.array([0.0, 0.0, 0.05])})
    node.setup(context=RunContext(robot=robot, sheet=SheetSpec.square()))
    return node, robot, geometry, pin


def test_each_pin_in_turn_leaves_off_the_sheet_and_presses_its_spot_again():
    node, robot, geometry, pin = _pinned()
    spots = node._pin_spots(geometry, pin)
    for _ in node._reseat_pins(geometry, pin):
        robot.advance()
    order = [tip for tip, _ in robot.commands]
    assert order.index(HOLD) > len(order) - 1 - order[::-1].index(SECOND_HOLD)  # one at a time
    for tip in (SECOND_HOLD, HOLD):
        path = np.array([p for t, p in robot.commands if t == tip])
        assert np.abs(path[:, :2]).max() > 0.075  # off the sheet, past its nearest edge
        assert np.linalg.norm(path[-1] - spots[tip]) < 1e-9
        assert robot.pressing[tip] is not None
        assert robot.pressing[tip].target_force_n == node.params.pin_force_n


def test_the_nail_lays_the_corner_down_the_pins_leave_before_it_and_both_hands_clear_the_sheet():
    node, robot, geometry, _ = _pinned()
    for _ in node._corner_sweep(geometry):
        robot.advance()
    onto = geometry.onto_corner[:2]
    on_paper = [p for t, p in robot.commands if t == PRESS and p[2] <= CONTACT_HEIGHT_M + 1e-9]
    from_onto = [np.linalg.norm(p[:2] - onto) * 1000 for p in on_paper]
    assert robot.pressing[PRESS] is not None  # slid under impedance
    # from 8 mm beyond the pins out to corner_sweep_mm (0.1 mm: the fold's reach is rounded)
    assert abs(from_onto[0] - (node.params.pin_mm - 8.0)) < 0.1
    assert abs(from_onto[-1] - node.params.corner_sweep_mm) < 0.1
    assert np.all(np.diff(from_onto) <= 1e-9)
    robot.commands.clear()
    for _ in node._let_go(geometry):
        robot.advance()
    released = [t for t, p in robot.commands if np.isnan(p).all()]
    assert released == [HOLD, SECOND_HOLD, PRESS]
    first_pin_move = [t for t, _ in robot.commands[:2]]
    assert sorted(first_pin_move) == [HOLD, SECOND_HOLD]  # one move of both
    nail_lifts = next(k for k, (t, _) in enumerate(robot.commands) if t == PRESS)
    assert all(t == PRESS or np.isnan(p).all() or p[2] > 0.04  # the pins are up
               for t, p in robot.commands[nail_lifts:])
    for tip, arm in ((HOLD, "right_arm"), (SECOND_HOLD, "right_arm"), (PRESS, "left_arm")):
        last = [p for t, p in robot.commands if t == tip and not np.isnan(p).all()][-1]
        hand = robot.joint_positions(arm)
        for s in np.linspace(0.0, 1.0, 20):  # nothing from fingertip to hand over the sheet
            assert np.abs(last[:2] + s * (hand[:2] - last[:2])).max() > 0.075 + 0.01, tip


def test_strokes_run_from_the_crease_middle_out_to_each_end_never_across_it(monkeypatch):
    monkeypatch.setattr(apply_fold, "outer_edge", lambda *_, **__: None)  # no edge seen
    node, robot, geometry, _ = _pinned()
    for _ in node._strokes(geometry):
        robot.advance()
    nail = np.array([p for t, p in robot.commands if t == PRESS])
    down = np.flatnonzero(nail[:, 2] <= CONTACT_HEIGHT_M + 1e-9)
    passes = np.split(down, np.flatnonzero(np.diff(down) > 1) + 1)  # lifted in between
    along = [(nail[i, :2] - geometry.mid) @ geometry.along for i in passes]
    half = node._half_crease(geometry)
    assert len(along) == 2 * node.params.strokes
    for out, back in zip(along[::2], along[1::2], strict=True):
        assert out[0] == pytest.approx(0.0, abs=1e-6) and out[-1] == pytest.approx(half)
        assert back[0] == pytest.approx(0.0, abs=1e-6) and back[-1] == pytest.approx(-half)
        assert np.all(np.diff(out) >= -1e-9) and np.all(np.diff(back) <= 1e-9)


def test_a_stroke_presses_inside_the_edge_it_sees_ahead_where_the_nose_curves_inward(
        monkeypatch):
    geometry = _diagonal_fold()

    def nose(along: float) -> float:
        """The sheet's outer edge (m from the crease toward the moving side): at the line in the
        middle, curving 15 mm inside it toward the crease's ends."""
        return -0.015 * (along / geometry.reach_m) ** 2

    def seen(frame, start, direction, length_m, table_z):
        along = float((np.asarray(start) - geometry.mid) @ geometry.along)
        across = float((np.asarray(start) - geometry.mid) @ geometry.toward)
        return nose(along) - across

    monkeypatch.setattr(apply_fold, "outer_edge", seen)
    node, robot, _, _ = _pinned()
    end = node._half_crease(geometry)
    for _ in node._stroke(geometry, end):
        robot.advance()
    inset = node.params.crease_inset_mm / 1000.0
    ahead = node.params.track_ahead_mm / 1000.0
    step = node.params.track_step_mm / 1000.0
    down = [p for t, p in robot.commands if t == PRESS and p[2] <= CONTACT_HEIGHT_M + 1e-9]
    along = np.array([(p[:2] - geometry.mid) @ geometry.along for p in down])
    across = np.array([(p[:2] - geometry.mid) @ geometry.toward for p in down])
    stops = np.flatnonzero((np.abs(along / step - np.round(along / step)) < 1e-6) & (along > 0))
    assert len(stops) >= 10
    for k in stops:  # where each step ends, the nail presses inside the edge seen ahead of it
        assert across[k] == pytest.approx(nose(min(along[k] + ahead, end)) - inset, abs=1e-6)
    assert along[-1] == pytest.approx(end)
    assert across[-1] < -0.012  # followed the nose inward, 15 mm at the crease's end
