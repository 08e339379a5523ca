"""A fingertip pressing the sheet onto the table pins it: its force goes through the paper,
not past it to the table, so friction holds the sheet where the finger presses."""

import mujoco
import numpy as np

from paperhand.robots import dual_arm
from paperhand.robots.interface import ImpedanceSetpoint
from paperhand.sheet import SheetSpec
from paperhand.world.origami import OrigamiParams, build


def _normal_force_by_partner(world, fingertip: str) -> dict[str, float]:
    model, data = world.model, world.data
    tip = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, dual_arm.tip_geom(fingertip))
    force = np.zeros(6)
    totals: dict[str, float] = {}
    for i in range(data.ncon):
        contact = data.contact[i]
        if tip not in (contact.geom[0], contact.geom[1]):
            continue
        side = 0 if contact.geom[0] == tip else 1
        other = contact.geom[1 - side]
        name = "paper" if contact.flex[1 - side] >= 0 else mujoco.mj_id2name(
            model, mujoco.mjtObj.mjOBJ_GEOM, int(other))
        mujoco.mj_contactForce(model, data, i, force)
        totals[name] = totals.get(name, 0.0) + float(force[0])
    return totals


def test_a_pressing_fingertip_puts_its_force_into_the_paper():
    world = build(OrigamiParams(fold=("C", "A")), SheetSpec.square(), seed=1)
    robot = world.robot
    try:
        spot = world.point_position("A") * 0.5 + world.point_position("C") * 0.5
        spot = spot + np.array([0.003, -0.002, 0.0])  # inside a cell, between mesh vertices
        for height, decisions in ((0.03, 300), (0.0075, 100)):  # the arm settles first
            target = np.r_[spot[:2], height]
            for _ in range(decisions):
                robot.set_fingertip_target("g1", target)
                robot.advance()
        robot.set_impedance("g1", ImpedanceSetpoint(target_force_n=3.0, mass=0.5, damping=60.0,
                                                    stiffness=30.0))
        for _ in range(200):
            robot.advance()
        forces = _normal_force_by_partner(world, "g1")
        assert 2.5 < forces.get("paper", 0.0) < 3.5, forces
        assert forces.get("paper", 0.0) > 0.9 * sum(forces.values()), forces
        # Test-only disturbance: 0.2 N along x spread over the sheet, 20x what friction on
        # its own weight holds. Pinned, the sheet moves only as much as the fingertip does.
        before_pull = world._vertices().copy()
        sheet_before = before_pull.mean(axis=0)
        tip_before = robot.fingertip_pose("g1").position
        vertex_bodies = world.model.flex_vertbodyid[world.vert0 : world.vert0 + len(before_pull)]
        world.data.xfrc_applied[vertex_bodies, 0] = 0.2 / len(vertex_bodies)
        for _ in range(50):
            robot.advance()
        world.data.xfrc_applied[:] = 0.0
        sheet_moved = world._vertices().mean(axis=0) - sheet_before
        tip_moved = robot.fingertip_pose("g1").position - tip_before
        assert np.linalg.norm((sheet_moved - tip_moved)[:2]) < 0.001
    finally:
        world.close()
