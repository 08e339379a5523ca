"""The hand/arm interface: everything a behaviour may know about and do to the robot.

A behaviour sees the world as a robot would: its own clock, joint states, fingertip poses and
forces, and camera frames. It acts by handing references to the robot's own controllers
(joint position targets, periodic joint trajectories, fingertip targets, impedance set-points),
which the robot runs at its control rate (1 kHz) between decisions. The MuJoCo backends in
``paperhand.robots`` implement this; a real robot would implement the same class.

Time only moves through :meth:`HandArm.advance`, which runs the controllers for one decision
period. Nothing in a behaviour reads the wall clock.
"""

from __future__ import annotations

import abc
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

JointReference = Callable[[float], np.ndarray]
"""A joint-space reference: robot time in seconds -> target joint positions (rad or m)."""


class RobotError(RuntimeError):
    """The robot cannot do what was asked (unknown joint, unreachable target, fault)."""


class RobotFault(RobotError):
    """The robot or its world stopped being trustworthy (diverged, ejected, tunnelled).

    The runner ends a run with status ERROR on this, naming ``reason`` and ``time_s``.
    """

    def __init__(self, reason: str, time_s: float) -> None:
        super().__init__(f"{reason} at t={time_s:.3f} s")
        self.reason = reason
        self.time_s = time_s


@dataclass(frozen=True)
class Pose:
    """A position (m) and orientation (unit quaternion w, x, y, z) in the robot's base frame."""

    position: np.ndarray
    quaternion: np.ndarray = field(default_factory=lambda: np.array([1.0, 0.0, 0.0, 0.0]))


@dataclass(frozen=True)
class CameraIntrinsics:
    """Pinhole intrinsics in pixels, and the camera's pose in the robot's base frame."""

    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float
    pose: Pose


@dataclass(frozen=True)
class Frame:
    """One camera image, stamped with the robot time at which it was taken.

    ``rgb`` is HxWx3 uint8; ``depth`` (metres along the optical axis, HxW float32) is present
    only for depth cameras.
    """

    camera: str
    time_s: float
    rgb: np.ndarray
    intrinsics: CameraIntrinsics
    depth: np.ndarray | None = None


@dataclass(frozen=True)
class ImpedanceSetpoint:
    """Position-based impedance along one axis of a fingertip (Namiki & Yokosawa eq. 3).

    M Δz̈ + D Δż + K Δz = F - F_d, where Δz is the offset added to the commanded position.
    """

    axis: tuple[float, float, float] = (0.0, 0.0, 1.0)
    target_force_n: float = 1.0
    mass: float = 1.0
    damping: float = 40.0
    stiffness: float = 200.0


class HandArm(abc.ABC):
    """A robot with fingers (and possibly arms), cameras and a clock.

    Groups name sets of joints ("feed_finger", "left_arm", ...); fingertips and cameras are
    named too. Which names exist is the robot's business: :meth:`describe` lists them.
    """

    @property
    @abc.abstractmethod
    def name(self) -> str:
        """The robot's registry name, e.g. ``"senoo-hand"``."""

    @property
    @abc.abstractmethod
    def time_s(self) -> float:
        """The robot's clock in seconds since the run began (simulated time in simulation)."""

    @property
    @abc.abstractmethod
    def decision_period_s(self) -> float:
        """How much robot time one :meth:`advance` covers (one behaviour-tree tick)."""

    @property
    @abc.abstractmethod
    def control_period_s(self) -> float:
        """The period of the robot's own controllers (1 ms for 1 kHz)."""

    @abc.abstractmethod
    def advance(self) -> None:
        """Run the robot's controllers and the world for one decision period.

        Raises :class:`RobotFault` when the robot or world is no longer trustworthy.
        """

    @abc.abstractmethod
    def describe(self) -> Mapping[str, Sequence[str]]:
        """Names this robot knows: keys ``joints``, ``groups``, ``fingertips``, ``cameras``."""

    # Joints ------------------------------------------------------------------------------
    @abc.abstractmethod
    def joint_names(self, group: str | None = None) -> list[str]:
        """Joint names, all of them or those of one group, in a fixed order."""

    @abc.abstractmethod
    def joint_positions(self, group: str | None = None) -> np.ndarray:
        """Measured joint positions (rad or m), ordered as :meth:`joint_names`."""

    @abc.abstractmethod
    def joint_velocities(self, group: str | None = None) -> np.ndarray:
        """Measured joint velocities (rad/s or m/s)."""

    @abc.abstractmethod
    def joint_torques(self, group: str | None = None) -> np.ndarray:
        """Commanded actuator torques or forces (N·m or N), as sent by the controllers."""

    @abc.abstractmethod
    def set_joint_targets(self, group: str, targets: np.ndarray) -> None:
        """Hold the joints of ``group`` at constant position targets (PD at the control rate)."""

    @abc.abstractmethod
    def set_joint_reference(self, group: str, reference: JointReference) -> None:
        """Track a time-varying reference, evaluated by the controller at every control step."""

    # Fingertips --------------------------------------------------------------------------
    @abc.abstractmethod
    def fingertip_pose(self, fingertip: str) -> Pose:
        """Measured pose of a fingertip (forward kinematics of measured joints)."""

    @abc.abstractmethod
    def fingertip_force(self, fingertip: str) -> np.ndarray:
        """Contact force on the fingertip in the base frame (N), from its force sensor."""

    def set_fingertip_target(self, fingertip: str, position: np.ndarray) -> None:
        """Move a fingertip toward a Cartesian position (m); the robot solves the IK."""
        raise RobotError(f"robot {self.name!r} has no Cartesian fingertip control")

    def set_impedance(self, fingertip: str, setpoint: ImpedanceSetpoint | None) -> None:
        """Switch position-based impedance control on (or off with ``None``) for a fingertip."""
        raise RobotError(f"robot {self.name!r} has no impedance control")

    def set_grip(self, fingertip: str, closed: bool) -> None:
        """Close or open a fingertip's pinch (e.g. nail against pad) on what it presses."""
        raise RobotError(f"robot {self.name!r} has no pinch on {fingertip!r}")

    def release_fingertip(self, fingertip: str) -> None:
        """Stop Cartesian control of a fingertip and let it return to its rest posture."""
        raise RobotError(f"robot {self.name!r} has no Cartesian fingertip control")

    def hold_wrist(self, fingertip: str, held: bool) -> None:
        """Keep the arm that carries ``fingertip`` where it is (``held``), so that moving one
        finger of a hand cannot drag another finger that holds something; its fingers then
        reach by their own joints. ``False`` lets the arm follow its fingertips again."""
        raise RobotError(f"robot {self.name!r} has no arm that follows its fingertips")

    # Range sensors -----------------------------------------------------------------------
    def range_m(self, sensor: str) -> float:
        """Distance a range (laser displacement) sensor reads, m; −1 when nothing is in range."""
        raise RobotError(f"robot {self.name!r} has no range sensor {sensor!r}")

    # Cameras -----------------------------------------------------------------------------
    @abc.abstractmethod
    def camera_frame(self, camera: str) -> Frame:
        """The latest image of a camera at the current robot time (rendered on demand)."""

    def camera_intrinsics(self, camera: str) -> CameraIntrinsics:
        """Intrinsics and pose of a camera, without taking a picture."""
        return self.camera_frame(camera).intrinsics
