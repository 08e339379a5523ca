"""The periodic trajectory generator θ = α sin(ωt + φ) + β and its stroke boundaries."""

import math

import numpy as np
import pytest

from paperhand.behaviours.primitives.feed import FeedParams
from paperhand.robots.periodic import PeriodicStroke, Sinusoid


def _sinusoid(boundary: float = 0.0) -> Sinusoid:
    return FeedParams(boundary_rad=boundary).sinusoid()


def test_follows_equation_7():
    s = _sinusoid()
    for t in (0.0, 0.013, 0.1, 0.37):
        expected = [
            0.1 * math.sin(8 * math.pi * t + math.pi) + 0.2,
            0.3 * math.sin(8 * math.pi * t + math.pi / 2) + 1.2,
        ]
        assert s.at(t) == pytest.approx(expected)
    assert s.period_s == pytest.approx(0.25)


def test_stroke_starts_and_ends_on_its_boundary():
    s = _sinusoid(boundary=2.787)
    stroke = PeriodicStroke(
        s, begin_s=1.0, origin=np.array([0.0, 0.5]), strokes=3, approach_s=0.1, lead_in=True
    )
    assert stroke(1.0) == pytest.approx([0.0, 0.5])
    assert stroke.start_s == pytest.approx(1.0 + 0.1 + 0.125)
    assert stroke(stroke.start_s) == pytest.approx(s.boundary_posture)
    assert stroke.end_s == pytest.approx(stroke.start_s + 0.75)
    assert stroke(stroke.end_s + 5.0) == pytest.approx(s.boundary_posture)
    assert stroke.strokes_done(stroke.start_s + 0.3) == 1
    # continuous: the approach ends where the lead-in begins
    join = stroke.start_s - stroke.lead_s
    assert stroke(join - 1e-6) == pytest.approx(stroke(join + 1e-6), abs=1e-4)


def test_stop_at_next_boundary_finishes_the_current_stroke():
    stroke = PeriodicStroke(_sinusoid(), 0.0, np.zeros(2), strokes=None)
    assert math.isinf(stroke.end_s)
    end = stroke.stop_at_next_boundary(0.6)
    assert end == pytest.approx(0.75)
    assert stroke.finished(0.75) and not stroke.finished(0.74)


def test_cut_short_goes_straight_back_to_the_boundary():
    from paperhand.behaviours import finger_strokes
    from paperhand.behaviours.context import RunContext
    from paperhand.sheet import SheetSpec

    class Robot:
        name, time_s = "senoo-hand", 0.0

        def __init__(self):
            self.references = {}

        def set_joint_reference(self, group, reference):
            self.references[group] = reference

        def joint_positions(self, group):
            return np.zeros(2)

    robot = Robot()
    context = RunContext(robot=robot, sheet=SheetSpec(size_mm=(91, 55), kind="stack"))
    s = _sinusoid(boundary=2.787)
    stroke = finger_strokes.start(context, "feed_finger", s, 0.0, None, 0.08)
    mid = stroke.start_s + 0.1
    back = finger_strokes.cut_short(context, "feed_finger", mid, 0.05)
    assert back(mid) == pytest.approx(stroke(mid))
    assert back(mid + 0.05) == pytest.approx(s.boundary_posture)
    assert finger_strokes.stop(context, "feed_finger", mid) == pytest.approx(mid + 0.05)


class _Recorder:
    """Just enough of a robot for the stroke hand-over: the reference each group follows."""

    def __init__(self) -> None:
        self.references: dict = {}

    def joint_positions(self, group: str) -> np.ndarray:
        return np.array([0.3, 0.9])

    def set_joint_reference(self, group: str, reference) -> None:
        self.references[group] = reference


def test_a_stroke_queued_behind_an_early_return_keeps_that_return_smooth():
    """Feed left at once on overlap (§6.2) and taken up again before its finger is back on
    the boundary: the finger finishes the way back, then strokes; its reference never jumps."""
    from paperhand.behaviours import finger_strokes
    from paperhand.behaviours.context import RunContext
    from paperhand.sheet import SheetSpec

    robot = _Recorder()
    context = RunContext(robot=robot, sheet=SheetSpec(size_mm=(91, 55), kind="stack", count=2))
    s = _sinusoid(boundary=5.297)
    finger_strokes.start(context, "feed_finger", s, 0.0, None, 0.08)
    finger_strokes.cut_short(context, "feed_finger", 0.5, 0.08)  # mid-stroke, back by 0.58 s
    back = robot.references["feed_finger"]
    stroke = finger_strokes.start(context, "feed_finger", s, 0.52, 3, 0.08)
    reference = robot.references["feed_finger"]
    before = [back(t) for t in np.arange(0.5, 0.52, 0.001)]
    path = np.array(before + [reference(t) for t in np.arange(0.52, stroke.end_s, 0.001)])
    assert np.abs(np.diff(path, axis=0)).max() < 0.02  # rad per ms: no jump
    assert reference(stroke.start_s + 0.1) == pytest.approx(stroke(stroke.start_s + 0.1))
