"""What one Table 1 stroke does to the stack in the shipped tasks' physics, by ground truth:
how far the top and second cards move, and that the case and follower move no card along its
plane by themselves."""

import numpy as np
import py_trees
from _card_stacks import STACK, TASK_PHYSICS

import paperhand  # noqa: F401  (sets MUJOCO_GL before MuJoCo loads)
from paperhand.behaviours.context import RunContext
from paperhand.behaviours.primitives.feed import Feed, FeedParams
from paperhand.behaviours.primitives.return_ import Return, ReturnParams
from paperhand.world.card_stack import CardStackParams, build


def _world(top):
    frictions = tuple(top) + (0.4,) * (STACK.count - 1 - len(top))
    world = build(CardStackParams(friction_values=frictions, **TASK_PHYSICS), STACK, seed=0)
    return world, RunContext(robot=world.robot, sheet=STACK)


def _moved_mm(world):
    rear, _ = world.truth._rear_and_lead(world.data)
    rest = np.array([world.geometry.rest_rear_d(i) for i in range(world.geometry.count)])
    return (rear - rest) * 1000.0


def _run(behaviour, world, context):
    """Tick ``behaviour`` against the world until it succeeds."""
    behaviour.setup(context=context)
    while behaviour.status != py_trees.common.Status.SUCCESS:
        behaviour.tick_once()
        world.robot.advance()


def _moved_at_boundaries(world, context, strokes):
    """Card displacements at each stroke boundary of a ``strokes``-stroke feed."""
    feed = Feed("feed", FeedParams(strokes=strokes))
    feed.setup(context=context)
    feed.tick_once()
    stroke = feed.stroke
    boundaries = [stroke.start_s + k * stroke.sinusoid.period_s for k in range(strokes + 1)]
    seen = []
    while feed.status == py_trees.common.Status.RUNNING:
        world.robot.advance()
        if boundaries and world.robot.time_s >= boundaries[0]:
            boundaries.pop(0)
            seen.append(_moved_mm(world))
        feed.tick_once()
    return np.array(seen)


def test_a_table1_stroke_drags_the_top_card_along_its_flank():
    """Each full stroke moves the top card 10-20 mm (Senoo et al. report about a third of
    the 91 mm card, ~30 mm, on the real hand); the second card, behind a stronger interface,
    under 2 mm."""
    world, context = _world((0.25,))
    moved = _moved_at_boundaries(world, context, 3)
    per_stroke = np.diff(moved, axis=0)
    assert np.all((per_stroke[:, 0] > 10.0) & (per_stroke[:, 0] < 20.0)), per_stroke[:, :2]
    assert np.all(np.abs(per_stroke[:, 1]) < 2.0), per_stroke[:, :2]


def test_return_pushes_the_second_card_back_and_leaves_the_top_one():
    world, context = _world((0.5, 0.2))
    _run(Feed("feed", FeedParams(strokes=1)), world, context)
    before = _moved_mm(world)
    assert before[0] > 10.0 and before[1] > 10.0, before[:3]
    _run(Return("return", ReturnParams(strokes=3)), world, context)
    after = _moved_mm(world)
    assert before[1] - after[1] > 3.0, (before[:3], after[:3])
    assert after[0] > before[0] - 2.0, (before[:3], after[:3])


def test_the_case_and_follower_move_no_card_along_its_plane():
    """Fingers at rest clear of the stack for 2 s: the follower presses the stack along its
    normal only; no card slides toward the fingers' stroke or out of the case."""
    world, _ = _world(())
    before = _moved_mm(world)
    for _ in range(400):
        world.robot.advance()
    moved = _moved_mm(world) - before
    assert np.abs(moved).max() < 0.3, moved
