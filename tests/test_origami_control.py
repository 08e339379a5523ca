"""Damped Gauss-Newton IK reaches fingertip targets; the discrete impedance law settles on the
target force against a spring-like surface."""

import mujoco
import numpy as np

from paperhand.robots import dual_arm
from paperhand.robots.ik import DampedGaussNewton
from paperhand.robots.impedance import PositionImpedance


def _robot_model() -> mujoco.MjModel:
    body, actuators, _ = dual_arm.robot_parts()
    return mujoco.MjModel.from_xml_string(
        f"<mujoco><worldbody>{body}</worldbody><actuator>{actuators}</actuator></mujoco>"
    )


def test_ik_reaches_random_targets_around_the_rest_posture():
    model = _robot_model()
    finger = dual_arm.LEFT.fingers[1]
    solver = DampedGaussNewton(model, dual_arm.tip_site("m2"), dual_arm.finger_joint_names(finger))
    data = mujoco.MjData(model)
    for joint, value in dual_arm.home_positions().items():
        data.qpos[model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, joint)]] = (
            value
        )
    data.qpos[solver.qpos_index] = np.radians(finger.rest_deg)
    mujoco.mj_kinematics(model, data)
    rest = data.site_xpos[solver.site].copy()
    rng = np.random.default_rng(0)
    for _ in range(20):
        target = rest + rng.uniform(-0.03, 0.03, 3)
        result = solver.solve(data.qpos, target, iterations=60)
        assert result.position_error_m < 1e-4, result


def test_impedance_settles_on_the_target_force():
    law = PositionImpedance(target_force_n=3.0, mass=0.5, damping=60.0, stiffness=300.0,
                            period_s=0.001)
    surface_z, stiffness_env, z_d = 0.0, 3000.0, 0.002
    for _ in range(5000):
        z = z_d + law.offset_m
        force = max(0.0, stiffness_env * (surface_z - z))
        law.update(force)
    z = z_d + law.offset_m
    force = stiffness_env * (surface_z - z)
    assert abs(force - 3.0 - 300.0 * law.offset_m) < 1e-3


def test_impedance_without_stiffness_reaches_the_target_force():
    law = PositionImpedance(target_force_n=3.0, mass=0.5, damping=60.0, stiffness=0.0,
                            period_s=0.001)
    for _ in range(20000):
        law.update(max(0.0, 3000.0 * (0.0 - (0.002 + law.offset_m))))
    assert abs(3000.0 * -(0.002 + law.offset_m) - 3.0) < 0.01


def test_impedance_moves_down_when_not_touching():
    law = PositionImpedance(target_force_n=1.0, mass=0.5, damping=60.0, stiffness=300.0,
                            period_s=0.001)
    offsets = [law.update(0.0) for _ in range(100)]
    assert offsets[-1] < offsets[0] < 0.0
