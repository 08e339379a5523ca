"""The dual-arm robot's fingertip forces come from a force sensor in each tip body, read as a
real robot reads its F/T sensors: tared at start, noisy, in the base frame, the force on the
fingertip from the world."""

import mujoco
import numpy as np
import pytest

from paperhand.robots import dual_arm
from paperhand.robots.interface import ImpedanceSetpoint
from paperhand.sheet import SheetSpec
from paperhand.world.origami import OrigamiParams, build

PRESS_N = 3.0
OFF_THE_SHEET = np.array([0.15, -0.12])


def _world(seed: int = 1, **params):
    return build(OrigamiParams(mesh_spacing_mm=25, fold=("C", "A"), **params), SheetSpec.square(), seed=seed)


def _hover(robot, spot: np.ndarray, height: float, decisions: int) -> None:
    for _ in range(decisions):
        robot.set_fingertip_target("g1", np.r_[spot[:2], height])
        robot.advance()


def _press(world, spot: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """g1 pressed at ``spot`` under impedance toward 3 N: (sensor readings, contact sums)."""
    robot = world._robot
    _hover(robot, spot, 0.03, 300)
    _hover(robot, spot, 0.0075, 100)
    robot.set_impedance("g1", ImpedanceSetpoint(target_force_n=PRESS_N, mass=0.5, damping=60.0,
                                                stiffness=0.0))
    for _ in range(300):
        robot.advance()
    read, truth = [], []
    for _ in range(50):
        robot.advance()
        read.append(robot.fingertip_force("g1"))
        truth.append(robot.contact_force("g1"))
    return np.array(read), np.array(truth)


def test_every_fingertip_has_a_force_sensor_in_its_tip_body():
    world = _world()
    try:
        model = world.model
        for tip in dual_arm.FINGERTIPS:
            sensor = model.sensor(dual_arm.ft_sensor(tip))
            assert sensor.type[0] == mujoco.mjtSensor.mjSENS_FORCE
            site_body = model.site_bodyid[sensor.objid[0]]
            assert model.body(site_body).name == f"{tip}_tip_body"
    finally:
        world.close()


@pytest.mark.parametrize("where", ["sheet", "table"])
def test_a_pressing_fingertip_reads_the_commanded_force(where):
    world = _world()
    try:
        middle = 0.5 * (world.point_position("A") + world.point_position("C"))
        spot = middle + np.array([0.003, -0.002, 0.0]) if where == "sheet" else OFF_THE_SHEET
        read, truth = _press(world, spot)
        assert read[:, 2].mean() == pytest.approx(PRESS_N, abs=0.15)
        # what the sensor adds to the contact force: the tip's weight since the tare, noise
        assert np.abs(read.mean(0) - truth.mean(0)).max() < 0.1
    finally:
        world.close()


def test_a_free_fingertip_reads_about_zero_after_the_tare():
    world = _world()
    try:
        robot = world._robot
        _hover(robot, OFF_THE_SHEET, 0.03, 300)
        readings = []
        for _ in range(50):
            robot.advance()
            readings.append([robot.fingertip_force(tip) for tip in dual_arm.FINGERTIPS])
        readings = np.array(readings)
        # the tip's weight (5 g) reappears where it turned since the tare: at most 2 m g
        assert np.linalg.norm(readings.mean(0), axis=1).max() < 2 * 0.005 * 9.81
        parked = readings[:, dual_arm.FINGERTIPS.index("m1")]
        assert parked.std(0) == pytest.approx(np.full(3, OrigamiParams.model_fields["force_noise_n"].default), rel=0.4)
    finally:
        world.close()


def test_a_fingertip_moved_in_free_air_reads_its_own_inertia_while_its_finger_swings():
    world = _world(force_noise_n=0.0)
    try:
        robot = world._robot
        reading = []
        for _ in range(300):
            robot.set_fingertip_target("g1", np.r_[OFF_THE_SHEET, 0.03])
            robot.advance()
            reading.append(np.linalg.norm(robot.fingertip_force("g1")))
        swing, carried = max(reading[:20]), max(reading[100:])
        assert swing > 1.0  # 5 g at over 200 m/s² while the joints jump to the IK posture
        assert carried < 2 * 0.005 * 9.81
    finally:
        world.close()


def _readings(seed: int) -> np.ndarray:
    world = _world(seed)
    try:
        robot = world._robot
        out = []
        for _ in range(20):
            robot.advance()
            out.append([robot.fingertip_force(tip) for tip in dual_arm.FINGERTIPS])
        return np.array(out)
    finally:
        world.close()


def test_the_reading_is_reproducible_per_seed():
    first, again, other = _readings(1), _readings(1), _readings(2)
    assert np.array_equal(first, again)
    assert not np.allclose(first, other)


def test_without_noise_a_resting_fingertip_reads_its_tare():
    world = _world(force_noise_n=0.0)
    try:
        robot = world._robot
        robot.advance()
        assert np.abs(robot.fingertip_force("m1")).max() < 1e-3
    finally:
        world.close()
