"""The card-stack world: strokes move cards only through contact friction, as the friction
argument of Senoo et al. predicts, and the camera count agrees with ground truth."""

import dataclasses

import mujoco
import numpy as np
import py_trees
import pytest
from _card_stacks import STACK

import paperhand  # noqa: F401  (sets MUJOCO_GL before MuJoCo loads)
from paperhand.behaviours import stack_vision
from paperhand.behaviours.context import RunContext
from paperhand.behaviours.primitives.feed import Feed, FeedParams
from paperhand.behaviours.primitives.return_ import Return, ReturnParams
from paperhand.behaviours.stack_vision import StackCamera
from paperhand.perception import marker_count
from paperhand.world.card_stack import CardStackParams, build


def _world(top):
    """μ of the top interfaces as given, 0.5 below them."""
    frictions = tuple(top) + (0.5,) * (STACK.count - 1 - len(top))
    world = build(CardStackParams(friction_values=frictions), STACK, seed=0)
    return world, RunContext(robot=world.robot, sheet=STACK)


def _run(node, context):
    node.setup(context=context)
    while True:
        node.tick_once()
        if node.status != py_trees.common.Status.RUNNING:
            return node.status
        context.robot.advance()


def _moved_mm(world):
    rear, _ = world.truth._rear_and_lead(world.data)
    rest = np.array([world.geometry.rest_rear_d(i) for i in range(world.geometry.count)])
    return (rear - rest) * 1000.0


def test_feed_drags_only_the_top_card_when_its_interface_is_weakest():
    world, context = _world((0.2,))
    assert _run(Feed("feed", FeedParams(strokes=4)), context) == py_trees.common.Status.SUCCESS
    moved = _moved_mm(world)
    assert moved[0] > 15.0
    assert np.all(np.abs(moved[1:]) < min(4.0, moved[0] / 5)), moved  # the rest creep a little
    assert context.signals["feed_ops"] == 4


def test_feed_drags_the_group_above_the_weakest_interface():
    world, context = _world((0.5, 0.2))
    _run(Feed("feed", FeedParams(strokes=4)), context)
    moved = _moved_mm(world)
    assert moved[0] > 15.0 and moved[1] > 15.0, moved
    assert np.all(np.abs(moved[2:]) < min(4.0, moved[1] / 5)), moved


def test_return_pushes_back_all_but_the_top_card():
    world, context = _world((0.5, 0.2))
    _run(Feed("feed", FeedParams(strokes=1)), context)
    before = _moved_mm(world)
    _run(Return("return", ReturnParams(strokes=5)), context)
    after = _moved_mm(world)
    assert before[1] - after[1] > 4.0, (before, after)
    assert abs(before[0] - after[0]) < 3.0, (before, after)
    assert context.signals["return_ops"] == 5


def test_camera_count_agrees_with_ground_truth():
    world, context = _world((0.2,))
    camera = StackCamera()
    assert round(stack_vision.strips_past(context, camera, 12.0)) == 0
    _run(Feed("feed", FeedParams(strokes=1)), context)
    moved = _moved_mm(world)
    assert moved[0] > 14.0 and moved[1] < 8.0
    assert round(stack_vision.strips_past(context, camera, 12.0)) == 1


def test_watchdog_names_an_ejected_card():
    world, _ = _world(())
    data = mujoco.MjData(world.model)
    data.qpos[:] = world.data.qpos
    card = world.model.joint("card2").qposadr[0]
    data.qpos[card : card + 3] = [0.0, 0.0, -0.5]
    mujoco.mj_forward(world.model, data)
    assert "card 2 ejected" in world.truth.watch(world.model, data)


def test_the_last_card_in_the_case_is_not_out_until_it_drops():
    stack = dataclasses.replace(STACK, count=2)
    world = build(CardStackParams(friction_values=(0.35,)), stack, seed=0)
    adr = world.model.joint("card0").qposadr[0]
    world.data.qpos[adr : adr + 3] += 0.1 * world.geometry.d  # card 0 past card 1 along the line
    mujoco.mj_forward(world.model, world.data)
    for _ in range(2):
        assert world.truth.watch(world.model, world.data) is None
    assert list(world.truth.out_at) == [0]
    card1 = world.model.joint("card1").qposadr[0]
    world.data.qpos[card1 + 2] -= 0.006  # card 1 sinks 6 mm where it stands: it tipped
    mujoco.mj_forward(world.model, world.data)
    world.truth.watch(world.model, world.data)
    assert list(world.truth.out_at) == [0]
    world.data.qpos[card1 : card1 + 3] += 0.065 * world.geometry.d  # its centre past the floor
    mujoco.mj_forward(world.model, world.data)
    world.truth.watch(world.model, world.data)
    assert sorted(world.truth.out_at) == [0, 1]


def test_a_card_tipped_over_on_the_floor_is_not_out():
    """Knocked off the face, a card leans 45° forward on the floor in front of the stack: its
    centre sinks over 5 mm, but it is still in the case (such cards stood up in the stack
    again, and were counted out with the card that left before them)."""
    world, _ = _world(())
    m, d, g = world.model, world.data, world.geometry
    adr = m.joint("card0").qposadr[0]
    bottom = g.card_centre(0) - 0.5 * g.height * g.up
    half = np.radians(-65.0) / 2  # 20° back to 45° forward, about the bottom edge
    quat = np.array([np.cos(half), *(np.sin(half) * g.d)])
    rot = np.empty(9)
    mujoco.mju_quat2Mat(rot, quat)
    turned = np.empty(4)
    mujoco.mju_mulQuat(turned, quat, d.qpos[adr + 3 : adr + 7].copy())
    d.qpos[adr : adr + 3] = bottom + rot.reshape(3, 3) @ (g.card_centre(0) - bottom)
    d.qpos[adr + 3 : adr + 7] = turned
    mujoco.mj_forward(m, d)
    centre = d.xpos[world.truth.bodies[0]]
    assert centre @ g.normal > g.front_offset  # in front of the stack
    assert centre[2] < g.card_centre(0)[2] - 0.006
    assert world.truth.watch(m, d) is None
    assert world.truth.out_at == {}


@pytest.mark.parametrize(("card", "behind"), [(1, 0), (5, 4)])
def test_watchdog_names_a_card_that_swapped_through_another(card, behind):
    world, _ = _world(())
    data = mujoco.MjData(world.model)
    data.qpos[:] = world.data.qpos
    adr = world.model.joint(f"card{card}").qposadr[0]
    data.qpos[adr : adr + 3] += 1.6e-3 * world.geometry.normal  # in front of card `behind`
    mujoco.mj_forward(world.model, data)
    assert world.truth.watch(world.model, data) == f"card {card} tunnelled through card {behind}"
    assert world.truth.watch(world.model, world.data) is None


@pytest.mark.parametrize("bad", [(0.3,) * 18, (0.3,) * 20])
def test_friction_values_must_match_the_stack(bad):
    with pytest.raises(ValueError):
        build(CardStackParams(friction_values=bad), STACK, seed=0)


def _force_contact_by_contact(robot, geoms):
    ids = {robot.model.geom(g).id for g in geoms}
    total, wrench = np.zeros(3), np.zeros(6)
    for i in range(robot.data.ncon):
        contact = robot.data.contact[i]
        first, second = contact.geom1 in ids, contact.geom2 in ids
        if first != second:
            mujoco.mj_contactForce(robot.model, robot.data, i, wrench)
            force = contact.frame.reshape(3, 3).T @ wrench[:3]
            total += -force if first else force
    return total


def test_fingertip_force_is_the_sum_over_the_tips_contacts():
    _, context = _world((0.2,))
    feed = Feed("feed", FeedParams(strokes=2))
    feed.setup(context=context)
    pressed = 0
    for _ in range(80):
        feed.tick_once()
        context.robot.advance()
        for tip in ("feed", "return"):
            reading = context.robot.fingertip_force(tip)
            expected = _force_contact_by_contact(context.robot, (f"{tip}_rubber", f"{tip}_link"))
            np.testing.assert_array_equal(reading, expected)
            pressed += bool(np.linalg.norm(reading) > 0.1)
    assert pressed > 3  # the comparison covered contacts


def _noisy_world():
    world = build(CardStackParams(image_noise_std=20.0), STACK, seed=3)
    return world, RunContext(robot=world.robot, sheet=STACK)


def test_frames_an_observer_renders_do_not_change_the_image_noise():
    watched, watched_context = _noisy_world()
    plain, plain_context = _noisy_world()
    for _ in range(3):
        watched.robot.camera_frame("stack")  # an observer's frame
        watched.robot.advance()
        plain.robot.advance()
    seen = stack_vision.strips_past(watched_context, StackCamera(), 12.0)
    assert seen == stack_vision.strips_past(plain_context, StackCamera(), 12.0)
    np.testing.assert_array_equal(
        watched.robot.camera_frame("stack").rgb, plain.robot.camera_frame("stack").rgb
    )
    assert watched_context.signals["vision_frames"] == 1
    assert watched.metrics()["camera_frames_rendered"] == 4


def test_a_contact_margin_spaces_the_cards_without_a_jolt():
    frictions = (0.35,) * (STACK.count - 1)
    world = build(
        CardStackParams(friction_values=frictions, card_contact_margin_mm=0.1), STACK, seed=0
    )
    bodies = world.truth.bodies
    before = world.data.xpos[bodies].copy()
    for _ in range(10):
        world.robot.advance()
    moved = np.linalg.norm(world.data.xpos[bodies] - before, axis=1)
    assert moved.max() < 2e-4, moved
    gaps = np.diff(world.data.xpos[bodies] @ world.geometry.normal)
    assert np.allclose(-gaps, 0.3e-3, atol=0.05e-3), gaps


def test_coarse_meshes_leave_the_stack_image_unchanged():
    """The stack camera's coarse tessellation draws the picture the default one draws."""
    world, context = _world((0.5, 0.2))
    fine = mujoco.Renderer(world.model, 24, 200)
    feed = Feed("feed", FeedParams(strokes=2))
    feed.setup(context=context)
    counts = []
    for tick in range(1, 241):
        feed.tick_once()
        world.robot.advance()
        if tick % 40:
            continue
        frame = world.robot.camera_frame("stack")
        fine.update_scene(world.data, camera="stack")
        fine.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = 0
        reference = fine.render()
        differ = np.abs(frame.rgb.astype(int) - reference.astype(int)).max(axis=-1) > 8
        assert differ.mean() < 0.005, (tick, int(differ.sum()))
        cal = marker_count.calibration_from_pinhole(
            frame.intrinsics.fx, frame.intrinsics.cx, 80.0, 45.0, 1.0, -1
        )
        counts.append(
            (
                marker_count.sheets_past(frame.rgb, cal, 12.0),
                marker_count.sheets_past(reference, cal, 12.0),
            )
        )
    fine.close()
    assert all(a == b for a, b in counts), counts
    assert counts[0][0] == 0 and counts[-1][0] == 2, counts  # the states span 0 to 2 sheets


def _follower_world(count, force):
    stack = dataclasses.replace(STACK, count=count)
    params = CardStackParams(friction_values=(0.35,) * (count - 1), follower_force_n=force)
    world = build(params, stack, seed=0)
    return world, RunContext(robot=world.robot, sheet=stack)


def _offsets(world):
    return world.data.xpos[world.truth.bodies] @ world.geometry.normal


@pytest.mark.parametrize("force", [0.0, 0.2])
def test_the_follower_pushes_the_stack_toward_the_fingers(force):
    """With the fingers clear, a follower moves the whole stack forward; a fixed wall does not."""
    world, _ = _follower_world(5, force)
    before = _offsets(world)
    for _ in range(200):  # 1 s
        world.robot.advance()
    moved = _offsets(world) - before
    if force == 0.0:
        assert mujoco.mj_name2id(world.model, mujoco.mjtObj.mjOBJ_JOINT, "follower") == -1
        assert np.abs(moved).max() < 5e-5, moved
    else:
        travel = world.data.qpos[world.model.joint("follower").qposadr[0]]
        assert 1e-4 < travel < 1e-3, travel
        assert np.all(moved > 0.5 * travel), (moved, travel)


def test_the_follower_is_a_wall_during_a_stroke():
    world, context = _follower_world(20, 0.2)
    adr = world.model.joint("follower").qposadr[0]
    feed = Feed("feed", FeedParams(strokes=3))
    feed.setup(context=context)
    travel = []
    while feed.status != py_trees.common.Status.SUCCESS:
        feed.tick_once()
        world.robot.advance()
        travel.append(world.data.qpos[adr])
    pressed_back = max(travel[i] - min(travel[i:]) for i in range(len(travel)))
    assert pressed_back < 0.4e-3, pressed_back  # a 2 N press pushes it back by a fraction of a mm
    assert context.signals["feed_ops"] == 3
