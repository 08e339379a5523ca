"""A compact summary of the robot's state, read only through the HandArm interface."""

from __future__ import annotations

from typing import Any

import numpy as np

from paperhand.robots.interface import HandArm

POSITION_DECIMALS = 6
FORCE_DECIMALS = 4


def _rounded(values: np.ndarray, decimals: int) -> list[Any]:
    return np.round(np.asarray(values, dtype=float), decimals).tolist()


class RobotStateReader:
    """Reads joint positions, commanded torques, fingertip positions and forces each tick.

    The order of joints and fingertips is fixed when it is created and goes into the header.
    """

    def __init__(self, robot: HandArm) -> None:
        self.robot = robot
        self.joints = list(robot.joint_names())
        self.fingertips = list(robot.describe().get("fingertips", ()))

    def layout(self) -> dict[str, list[str]]:
        return {"joints": self.joints, "fingertips": self.fingertips}

    def read(self) -> dict[str, Any]:
        robot = self.robot
        tips = self.fingertips
        positions = [robot.fingertip_pose(tip).position for tip in tips]
        forces = [robot.fingertip_force(tip) for tip in tips]
        return {
            "q": _rounded(robot.joint_positions(), POSITION_DECIMALS),
            "tau": _rounded(robot.joint_torques(), FORCE_DECIMALS),
            "tip_p": _rounded(np.reshape(positions, (len(tips), 3)), POSITION_DECIMALS),
            "tip_f": _rounded(np.reshape(forces, (len(tips), 3)), FORCE_DECIMALS),
        }
