"""What behaviours are handed: a robot seen through :class:`HandArm` and nothing else.

A simulated backend carries its MuJoCo model and data; a behaviour that reached them would see
ground truth no real robot has. :class:`InterfaceOnly` forwards the interface's methods to the
backend and has no other public attribute, so such a reach fails with ``AttributeError``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from paperhand.robots.interface import (
    CameraIntrinsics,
    Frame,
    HandArm,
    ImpedanceSetpoint,
    JointReference,
    Pose,
)


class InterfaceOnly(HandArm):
    def __init__(self, backend: HandArm) -> None:
        self.__backend = backend

    @property
    def name(self) -> str:
        return self.__backend.name

    @property
    def time_s(self) -> float:
        return self.__backend.time_s

    @property
    def decision_period_s(self) -> float:
        return self.__backend.decision_period_s

    @property
    def control_period_s(self) -> float:
        return self.__backend.control_period_s

    def advance(self) -> None:
        self.__backend.advance()

    def describe(self) -> Mapping[str, Sequence[str]]:
        return self.__backend.describe()

    def joint_names(self, group: str | None = None) -> list[str]:
        return self.__backend.joint_names(group)

    def joint_positions(self, group: str | None = None) -> np.ndarray:
        return self.__backend.joint_positions(group)

    def joint_velocities(self, group: str | None = None) -> np.ndarray:
        return self.__backend.joint_velocities(group)

    def joint_torques(self, group: str | None = None) -> np.ndarray:
        return self.__backend.joint_torques(group)

    def set_joint_targets(self, group: str, targets: np.ndarray) -> None:
        self.__backend.set_joint_targets(group, targets)

    def set_joint_reference(self, group: str, reference: JointReference) -> None:
        self.__backend.set_joint_reference(group, reference)

    def fingertip_pose(self, fingertip: str) -> Pose:
        return self.__backend.fingertip_pose(fingertip)

    def fingertip_force(self, fingertip: str) -> np.ndarray:
        return self.__backend.fingertip_force(fingertip)

    def range_m(self, sensor: str) -> float:
        return self.__backend.range_m(sensor)

    def set_fingertip_target(self, fingertip: str, position: np.ndarray) -> None:
        self.__backend.set_fingertip_target(fingertip, position)

    def set_impedance(self, fingertip: str, setpoint: ImpedanceSetpoint | None) -> None:
        self.__backend.set_impedance(fingertip, setpoint)

    def set_grip(self, fingertip: str, closed: bool) -> None:
        self.__backend.set_grip(fingertip, closed)

    def release_fingertip(self, fingertip: str) -> None:
        self.__backend.release_fingertip(fingertip)

    def hold_wrist(self, fingertip: str, held: bool) -> None:
        self.__backend.hold_wrist(fingertip, held)

    def camera_frame(self, camera: str) -> Frame:
        return self.__backend.camera_frame(camera)

    def camera_intrinsics(self, camera: str) -> CameraIntrinsics:
        return self.__backend.camera_intrinsics(camera)
