"""A scripted HandArm and a few test-only behaviours, for the compiler and control flow.

``ScriptedHandArm`` keeps a clock and a dictionary ``state`` that tests change; behaviours
registered here read it the way a real condition reads a sensor.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from py_trees.common import Status
from pydantic import Field

from paperhand.behaviours.base import Condition, Primitive
from paperhand.behaviours.registry import NodeSpec, Params, PointName, condition, primitive
from paperhand.params import Params as _Params
from paperhand.robots.interface import CameraIntrinsics, Frame, HandArm, Pose
from paperhand.sheet import SheetSpec
from paperhand.tasks.catalog import Catalog, WorldInfo

ROBOT = "test-double"


class ScriptedHandArm(HandArm):
    def __init__(self, decision_period_s: float = 0.01) -> None:
        self._time = 0.0
        self._period = decision_period_s
        self.state: dict[str, Any] = {}
        self.log: list[tuple[float, str]] = []
        self.targets: dict[str, np.ndarray] = {}

    @property
    def name(self) -> str:
        return ROBOT

    @property
    def time_s(self) -> float:
        return self._time

    @property
    def decision_period_s(self) -> float:
        return self._period

    @property
    def control_period_s(self) -> float:
        return 0.001

    def advance(self) -> None:
        self._time = round(self._time + self._period, 9)

    def describe(self) -> Mapping[str, Sequence[str]]:
        return {"joints": ["j1"], "groups": ["arm"], "fingertips": ["tip"], "cameras": ["cam"]}

    def joint_names(self, group: str | None = None) -> list[str]:
        return ["j1"]

    def joint_positions(self, group: str | None = None) -> np.ndarray:
        return self.targets.get("arm", np.zeros(1))

    def joint_velocities(self, group: str | None = None) -> np.ndarray:
        return np.zeros(1)

    def joint_torques(self, group: str | None = None) -> np.ndarray:
        return np.zeros(1)

    def set_joint_targets(self, group: str, targets: np.ndarray) -> None:
        self.targets[group] = np.asarray(targets, dtype=float)

    def set_joint_reference(self, group: str, reference: Any) -> None:
        self.targets[group] = np.asarray(reference(self._time), dtype=float)

    def fingertip_pose(self, fingertip: str) -> Pose:
        return Pose(np.zeros(3))

    def fingertip_force(self, fingertip: str) -> np.ndarray:
        return np.zeros(3)

    def camera_frame(self, camera: str) -> Frame:
        intrinsics = CameraIntrinsics(8, 6, 8.0, 8.0, 4.0, 3.0, Pose(np.zeros(3)))
        return Frame(camera, self._time, np.zeros((6, 8, 3), np.uint8), intrinsics)


class WorkParams(Params):
    duration_s: float = Field(0.05, gt=0, description="how long the work takes (robot time)")
    outcome: str = Field("success", pattern="^(success|failure)$")
    tag: str = "work"


@primitive("t_work", WorkParams, robots=(ROBOT,), label=lambda p: p.tag)
class Work(Primitive[WorkParams]):
    """Test primitive: works for duration_s of robot time, then succeeds or fails."""

    robots = (ROBOT,)

    def start(self) -> None:
        self.robot.log.append((self.now, f"start {self.params.tag}"))  # type: ignore[attr-defined]

    def step(self) -> Status:
        if self.now - self.started_at + 1e-9 < self.params.duration_s:
            return Status.RUNNING
        self.robot.log.append((self.now, f"end {self.params.tag}"))  # type: ignore[attr-defined]
        if self.params.outcome == "failure":
            return self.fail(f"{self.params.tag} failed as scripted")
        return Status.SUCCESS

    def terminate(self, new_status: Status) -> None:
        if new_status == Status.INVALID and self.active:
            self.robot.log.append((self.now, f"stop {self.params.tag}"))  # type: ignore[attr-defined]


class FlagParams(Params):
    flag: str = Field(description="key in the double's state")
    at_least: int = 1


@condition("t_flag", FlagParams, primary="flag", robots=(ROBOT,), label=lambda p: p.flag)
class Flag(Condition[FlagParams]):
    """Test condition: the double's state[flag] ≥ at_least."""

    robots = (ROBOT,)

    def evaluate(self) -> tuple[bool, str]:
        value = self.robot.state.get(self.params.flag, 0)  # type: ignore[attr-defined]
        return value >= self.params.at_least, f"{self.params.flag}={value}"


class PointsParams(Params):
    points: list[PointName] = Field(min_length=2, max_length=2)
    within_mm: float = Field(5.0, gt=0)


@condition("t_near", PointsParams, primary="points", robots=(ROBOT,))
class Near(Condition[PointsParams]):
    """Test condition over two named points (always true; checks validation of names)."""

    robots = (ROBOT,)

    def evaluate(self) -> tuple[bool, str]:
        return True, "near"


@primitive("t_touch", PointsParams, robots=(ROBOT,), label=lambda p: "→".join(p.points))
class Touch(Work):
    """Test primitive taking two point names."""

    def start(self) -> None:
        return None

    def step(self) -> Status:
        return Status.SUCCESS


class TableParams(_Params):
    friction: float = Field(0.5, gt=0)


@dataclass
class FakeWorldSpec:
    info: WorldInfo = field(default_factory=lambda: WorldInfo(ROBOT, TableParams, "test table"))


def double_catalog(extra_nodes: Mapping[str, NodeSpec] | None = None) -> Catalog:
    from paperhand.behaviours.registry import specs
    from paperhand.catalog import default_catalog

    base = default_catalog()
    return Catalog(
        nodes={**specs(), **(extra_nodes or {})},
        robots={**base.robots, ROBOT: "scripted test double"},
        worlds={**base.worlds, "test-table": FakeWorldSpec().info},
        colours=base.colours,
    )


def square() -> SheetSpec:
    return SheetSpec.square()
