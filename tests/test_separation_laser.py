"""The laser thickness gauge (Senoo et al. §6.2): the count it reads agrees with ground truth,
and it needs no edge markers."""

import types

import mujoco
import numpy as np
import py_trees
import pytest
from _card_stacks import STACK

import paperhand  # noqa: F401  (sets MUJOCO_GL before MuJoCo loads)
from paperhand.behaviours import stack_laser, stack_vision
from paperhand.behaviours.conditions.sheets_past import SheetsPast, SheetsPastParams
from paperhand.behaviours.conditions.top_sheet_separated import (
    TopSheetSeparated,
    TopSheetSeparatedParams,
)
from paperhand.behaviours.context import RunContext
from paperhand.behaviours.primitives.feed import Feed, FeedParams
from paperhand.behaviours.stack_laser import LaserGauge
from paperhand.behaviours.stack_vision import StackCamera
from paperhand.world.card_stack import CardStackParams, build

GAUGE = LaserGauge(sheet_spacing_mm=0.2)


def _world(top, **params):
    frictions = tuple(top) + (0.4,) * (STACK.count - 1 - len(top))
    world = build(
        CardStackParams(
            friction_values=frictions,
            timestep_s=0.0005,
            card_contact_margin_mm=0.2,
            impratio=1,
            follower_force_n=0.2,
            **params,
        ),
        STACK,
        seed=0,
    )
    return world, RunContext(robot=world.robot, sheet=STACK)


def _past_laser(world):
    """Cards whose leading edge is past the laser beams, by ground truth."""
    _, lead = world.truth._rear_and_lead(world.data)
    return int(np.count_nonzero(lead > world.geometry.leading_d + world.laser.past_edge))


def _feed_and_read(world, context, strokes):
    feed = Feed("feed", FeedParams(strokes=strokes))
    feed.setup(context=context)
    readings = []
    while feed.status != py_trees.common.Status.SUCCESS:
        feed.tick_once()
        world.robot.advance()
        if round(world.robot.time_s / 0.005) % 10 == 0:
            readings.append((stack_laser.sheets_between(context, GAUGE)[0], _past_laser(world)))
    return readings


@pytest.mark.parametrize(("top", "most"), [((0.25,), 1), ((0.5, 0.25), 2)])
def test_the_laser_count_agrees_with_ground_truth(top, most):
    world, context = _world(top)
    assert stack_laser.sheets_between(context, GAUGE) == (0, 0.0)
    readings = _feed_and_read(world, context, 2)
    agree = [min(seen, 2) == min(truth, 2) for seen, truth in readings]  # none, one, more
    assert np.mean(agree) > 0.9, readings
    assert min(max(seen for seen, _ in readings), 2) == most, readings


def test_the_laser_counts_cards_without_markers():
    world, context = _world((0.5, 0.25), markers=False)
    assert stack_vision.strips_past(context, StackCamera(), 0.0) == 0.0
    _feed_and_read(world, context, 2)
    condition = SheetsPast(
        "two", SheetsPastParams(at_least=2, sensor="laser", sheet_spacing_mm=0.2)
    )
    condition.setup(context=context)
    condition.tick_once()
    assert condition.status == py_trees.common.Status.SUCCESS
    assert context.signals["sheets_past"] == 2


def test_the_laser_sees_the_top_card_leave_once():
    world, context = _world((0.25,), markers=False)
    feed = Feed("feed", FeedParams(strokes=3, ip_amplitude_rad=0.45))
    feed.setup(context=context)
    seen = TopSheetSeparated("left", TopSheetSeparatedParams(sensor="laser"))
    seen.setup(context=context)
    events = 0
    while feed.status != py_trees.common.Status.SUCCESS:
        feed.tick_once()
        seen.tick_once()
        events += seen.status == py_trees.common.Status.SUCCESS
        world.robot.advance()
    assert list(world.truth.out_at) == [0], world.truth.out_at
    assert events == 1 and context.memory["sheets_separated"] == 1


@pytest.mark.parametrize(("reading_m", "count"), [(0.035, 1), (-1.0, 0), (0.0476, 0)])
def test_one_laser_tells_a_sheet_by_its_distance_step(reading_m, count):
    """``laser_step``: the x_sep sensor alone, a sheet there or none; the gauge is not read.
    (47.6 mm is the return finger at rest, beyond ``step_range_mm``.)"""
    readings = {"laser_sep": reading_m}
    robot = types.SimpleNamespace(time_s=0.0, range_m=lambda name: readings[name])
    context = RunContext(robot=robot, sheet=None)
    params = SheetsPastParams(at_least=1, at_most=1, sensor="laser", laser_step="laser_sep")
    condition = SheetsPast("leaving", params)
    condition.setup(context=context)
    condition.tick_once()
    assert context.signals["sheets_past"] == count
    assert (condition.status == py_trees.common.Status.SUCCESS) == (count == 1)


@pytest.mark.parametrize(
    ("out_mm", "near", "sep"), [(40, False, False), (50, True, False), (60, True, True)]
)
def test_the_lasers_at_and_beside_x_sep_see_a_card_by_where_its_edge_lies(out_mm, near, sep):
    """The top card slid ``out_mm`` along the face: the laser beside x_sep (45 mm) sees it once
    its edge is past 45 mm, the x_sep laser (55 mm) once past 55 mm, each by its step
    (nearer than 42 mm)."""
    world, context = _world((0.25,), markers=False)
    adr = world.model.joint("card0").qposadr[0]
    world.data.qpos[adr : adr + 3] += out_mm / 1000.0 * world.geometry.d
    mujoco.mj_forward(world.model, world.data)
    seen = {
        name: stack_laser.sheet_at(context, name, 42.0) is not None
        for name in ("laser_sep_near", "laser_sep")
    }
    assert seen == {"laser_sep_near": near, "laser_sep": sep}
