"""Where the strokes lie on the stack, by kinematics alone: the feed finger's pressing flank
reaches behind the leading edge of the last card of a 20-card stack (staggered 1 mm a card),
and the return finger's path stays clear of the case."""

import math

import mujoco
import numpy as np

import paperhand  # noqa: F401  (sets MUJOCO_GL before MuJoCo loads)
from paperhand.behaviours.stroke_params import FeedStroke, ReturnStroke
from paperhand.robots import senoo_hand
from paperhand.sheet import SheetSpec
from paperhand.world.card_stack import CardStackParams, build

STACK = SheetSpec(size_mm=(91, 55), kind="stack", count=20, thickness_mm=0.2, mass_g=1.5)
PHASES = np.linspace(0.0, 2 * math.pi, 145)


def _pose(world, finger, stroke, phase):
    s = stroke.sinusoid()
    theta = s.amplitude * np.sin(phase + s.phase) + s.offset
    for joint, angle in zip(("mp", "ip"), theta, strict=True):
        world.data.qpos[world.model.joint(f"{finger}_{joint}").qposadr[0]] = angle
    mujoco.mj_kinematics(world.model, world.data)


def test_the_feed_flank_reaches_behind_the_last_cards_leading_edge():
    world = build(CardStackParams(), STACK, seed=0)
    g, site = world.geometry, world.model.site("feed_tip").id
    touching = []
    for phase in PHASES:
        _pose(world, "feed", FeedStroke(), phase)
        tip = world.data.site_xpos[site]
        if tip @ g.n - g.face_n < senoo_hand.FINGERTIP_RADIUS_M:
            touching.append(tip @ g.d)
    last_lead = g.leading_d - (STACK.count - 1) * g.stagger
    rear_at_drop = g.leading_d + g.floor_overhang - 0.5 * g.length  # card 0 drops here
    world.close()
    assert min(touching) < last_lead - 0.002  # ≥ 2 mm of the flank on the 20th card
    assert rear_at_drop < min(touching)  # the top card still lies under all of it as it drops


def test_the_return_path_stays_clear_of_the_case():
    world = build(CardStackParams(), STACK, seed=0)
    m, d = world.model, world.data
    case = [m.geom(name).id for name in ("case_floor", "case_wall", "case_wall_upper", "case_side")]
    tips = [m.geom(name).id for name in ("return_link", "return_rubber")]
    nearest = np.inf
    for phase in PHASES:
        _pose(world, "return", ReturnStroke(), phase)
        for a in tips:
            for b in case:
                nearest = min(nearest, mujoco.mj_geomDistance(m, d, a, b, 0.05, None))
    world.close()
    assert nearest > 0.001
