"""The last card of a 20-card stack: once the cards in front of it have left, the follower
brings it forward to the feed finger, and the feed strokes take it out. In front of the last
card's leading edge no card lies between the follower plate and the feed finger; the plate's
slot at the fingers' height lets the strokes pass there instead of striking the plate and
holding it (and the last card) back."""

import math

import mujoco
import numpy as np
import py_trees
from _card_stacks import STACK, TASK_PHYSICS

import paperhand  # noqa: F401  (sets MUJOCO_GL before MuJoCo loads)
from paperhand.behaviours.context import RunContext
from paperhand.behaviours.primitives.feed import Feed, FeedParams
from paperhand.world.card_stack import CardStackParams, build

PLATE = ("case_wall", "case_wall_below_slot", "case_wall_above_slot")
FEED_TIP = ("feed_rubber", "feed_link")


def _only_the_last_card_left(follower_mm):
    """The first 19 cards lie flat in the bin; the follower has advanced ``follower_mm`` and
    the last card with it."""
    world = build(
        CardStackParams(friction_values=(0.35,) * (STACK.count - 1), **TASK_PHYSICS), STACK, 0
    )
    m, d, g = world.model, world.data, world.geometry
    flat = np.array([math.cos(math.pi / 4), math.sin(math.pi / 4), 0.0, 0.0])
    for i in range(STACK.count - 1):
        adr = m.joint(f"card{i}").qposadr[0]
        d.qpos[adr : adr + 3] = [-0.25 + 0.11 * (i % 5), -0.25 + 0.12 * (i // 5), -0.0795]
        d.qpos[adr + 3 : adr + 7] = flat
    last = m.joint(f"card{STACK.count - 1}").qposadr[0]
    d.qpos[last : last + 3] += follower_mm / 1000.0 * g.normal
    d.qpos[m.joint("follower").qposadr[0]] = follower_mm / 1000.0
    mujoco.mj_forward(m, d)
    return world, RunContext(robot=world.robot, sheet=STACK)


def _touching(model, data, names_a, names_b):
    ids_a = {model.geom(n).id for n in names_a}
    ids_b = {model.geom(n).id for n in names_b}
    return any(
        (c.geom1 in ids_a and c.geom2 in ids_b) or (c.geom2 in ids_a and c.geom1 in ids_b)
        for c in data.contact[: data.ncon]
    )


def test_the_follower_plate_has_a_slot_in_front_of_the_last_card():
    world, _ = _only_the_last_card_left(0.0)
    m, g = world.model, world.geometry
    last_lead = g.leading_d - (STACK.count - 1) * g.stagger
    plate = m.geom("case_wall")
    front_of_plate = world.data.geom_xpos[plate.id] @ g.d + plate.size[0]
    assert abs(front_of_plate - last_lead) < 1e-6  # whole height behind the last card's edge
    for name in PLATE[1:]:
        assert m.geom(name).bodyid == plate.bodyid  # the strips move with the follower


def test_the_feed_strokes_take_the_last_card_once_the_follower_brings_it():
    """19 × 0.4 mm of cards have left; the follower lags 2 mm behind (it is damped). The feed
    strokes pass through the slot while it comes forward, then take the card out."""
    world, context = _only_the_last_card_left(5.6)
    m, d = world.model, world.data
    before = world.truth._rear_and_lead(d)[1][-1]
    feed = Feed("feed", FeedParams(strokes=40))
    feed.setup(context=context)
    struck = False
    while (
        feed.status != py_trees.common.Status.SUCCESS and STACK.count - 1 not in world.truth.out_at
    ):
        feed.tick_once()
        world.robot.advance()
        struck |= _touching(m, d, FEED_TIP, PLATE)
    moved_mm = (world.truth._rear_and_lead(d)[1][-1] - before) * 1000.0
    assert not struck
    assert STACK.count - 1 in world.truth.out_at, moved_mm  # it dropped off the floor
