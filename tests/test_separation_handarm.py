"""The generic MuJoCo HandArm backend on a one-finger toy model (reused by other worlds)."""

import math

import mujoco
import numpy as np
import pytest

import paperhand  # noqa: F401  (sets MUJOCO_GL before MuJoCo renders)
from paperhand.robots.interface import RobotError, RobotFault
from paperhand.robots.mujoco_handarm import CameraSpec, Fingertip, HandArmLayout, MuJoCoHandArm
from paperhand.robots.pd import PDGains, pd_torque

TOY = """
<mujoco>
  <option timestep="0.0005"/>
  <worldbody>
    <camera name="eye" pos="0 -0.3 0.05" xyaxes="1 0 0 0 0 1" fovy="40"/>
    <geom name="wall" type="box" size="0.02 0.005 0.05" pos="0.06 -0.0112 0"/>
    <body name="link">
      <joint name="hinge" type="hinge" axis="0 0 1" damping="0.001" armature="1e-4"/>
      <geom type="capsule" fromto="0 0 0 0.06 0 0" size="0.005" mass="0.02"/>
      <geom name="tip" type="sphere" pos="0.06 0 0" size="0.006" mass="0.005"/>
      <site name="tip" pos="0.06 0 0"/>
    </body>
  </worldbody>
  <actuator><motor name="hinge" joint="hinge" ctrllimited="true" ctrlrange="-0.5 0.5"/></actuator>
</mujoco>
"""


def _robot(watchdog=None) -> MuJoCoHandArm:
    model = mujoco.MjModel.from_xml_string(TOY)
    data = mujoco.MjData(model)
    layout = HandArmLayout(
        name="toy",
        groups={"finger": ("hinge",)},
        gains={"hinge": PDGains(2.0, 0.02)},
        fingertips={"tip": Fingertip("tip", ("tip",))},
        cameras={"eye": CameraSpec(64, 48)},
    )
    return MuJoCoHandArm(model, data, layout, watchdog)


def test_pd_saturates_at_the_torque_limit():
    limits = np.array([[-0.5, 0.5]])
    assert pd_torque(
        np.array([10.0]), np.zeros(1), np.zeros(1), np.array([2.0]), np.zeros(1), limits
    ) == pytest.approx([0.5])


def test_rates_and_clock():
    robot = _robot()
    assert robot.control_period_s == pytest.approx(0.001)
    assert robot.decision_period_s == pytest.approx(0.005)
    robot.advance()
    assert robot.time_s == pytest.approx(0.005)


def test_tracks_a_reference_with_pd_at_the_control_rate():
    robot = _robot()
    robot.set_joint_reference("finger", lambda t: np.array([0.3 * math.sin(2 * math.pi * t)]))
    for _ in range(100):
        robot.advance()
    assert robot.joint_positions("finger")[0] == pytest.approx(0.3 * math.sin(math.pi), abs=0.05)
    robot.set_joint_targets("finger", np.array([0.5]))
    for _ in range(100):
        robot.advance()
    assert robot.joint_positions("finger")[0] == pytest.approx(0.5, abs=0.02)
    with pytest.raises(RobotError):
        robot.set_joint_targets("finger", np.zeros(2))
    with pytest.raises(RobotError):
        robot.joint_positions("thumb")


def test_fingertip_force_pushes_back_from_what_it_presses():
    robot = _robot()
    robot.set_joint_targets("finger", np.array([-0.2]))  # the tip presses toward −y
    for _ in range(40):
        robot.advance()
    force = robot.fingertip_force("tip")
    assert force[1] > 0.5, force  # the wall pushes the tip back toward +y
    assert abs(robot.joint_torques("finger")[0]) == pytest.approx(0.4, abs=0.1)


def test_camera_renders_on_demand_and_once_per_time():
    robot = _robot()
    frame = robot.camera_frame("eye")
    assert frame.rgb.shape == (48, 64, 3)
    assert robot.camera_frame("eye") is frame
    assert robot.frames_rendered == 1
    assert frame.intrinsics.fy == pytest.approx(24 / math.tan(math.radians(20)))
    robot.close()


def test_watchdog_faults_name_the_reason():
    robot = _robot(watchdog=lambda m, d: "toy tunnelled" if d.time > 0.006 else None)
    robot.advance()
    with pytest.raises(RobotFault, match="toy tunnelled"):
        robot.advance()
