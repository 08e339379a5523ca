"""A thin stack under the resting feed finger pushes the follower plate back, and the plate's
stop does not end that: with a stop 1 mm behind its start, a 10-card stack drove the plate onto
it within 1.5 s of returns, the stack became a rigid block under the feed tip, and the §6.2
routine stalled in return strokes in 4 of 5 runs (docs/sheet-separation.md)."""

import dataclasses

import py_trees
from _card_stacks import STACK, TASK_PHYSICS

import paperhand  # noqa: F401  (sets MUJOCO_GL before MuJoCo loads)
from paperhand.behaviours.context import RunContext
from paperhand.behaviours.primitives.feed import Feed, FeedParams
from paperhand.behaviours.primitives.return_ import Return, ReturnParams
from paperhand.world.card_stack import CardStackParams, build

TEN = dataclasses.replace(STACK, count=10)
FRICTIONS = (0.3524, 0.4401, 0.2788, 0.4397, 0.3124, 0.3347, 0.4155, 0.3318, 0.3599)
"""The draw of seed 1 of `--set cards=10`."""


def _run(behaviour, world, context, travel):
    behaviour.setup(context=context)
    while behaviour.status != py_trees.common.Status.SUCCESS:
        behaviour.tick_once()
        world.robot.advance()
        travel.append(float(world.data.qpos[world.model.joint("follower").qposadr[0]]))


def test_a_ten_card_stack_pushes_the_follower_back_clear_of_its_stop():
    params = CardStackParams(friction_values=FRICTIONS, **TASK_PHYSICS)
    world = build(params, TEN, seed=0)
    context = RunContext(robot=world.robot, sheet=TEN)
    travel: list[float] = []
    for _ in range(2):  # 7.3 s: two feed strokes, then 12 returns with the feed finger resting
        _run(Feed("feed", FeedParams(strokes=2)), world, context, travel)
        _run(Return("return", ReturnParams(strokes=12)), world, context, travel)
    world.close()
    stop = -params.follower_back_travel_mm / 1000.0
    assert min(travel) < -1.5e-3, min(travel)  # the 1 mm stop held it at -1.3 mm
    assert min(travel) > stop + 5e-3, (min(travel), stop)  # the stop is never reached
