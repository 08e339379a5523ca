"""A scripted HandArm and small hand-built trees for testing traces and views without MuJoCo."""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence

import numpy as np
import py_trees
from py_trees.common import Status

from paperhand.behaviours.base import Condition, Primitive
from paperhand.behaviours.context import RunContext
from paperhand.behaviours.registry import NodeSpec
from paperhand.params import Params
from paperhand.robots.interface import CameraIntrinsics, Frame, HandArm, Pose
from paperhand.sheet import SheetSpec

JOINTS = ("feed_root", "feed_tip", "return_root", "return_tip")
TIPS = ("feed", "return")


class ScriptedHand(HandArm):
    """Two fingers swinging on fixed sinusoids and one small camera; no physics."""

    def __init__(self, decision_period_s: float = 0.01, image_size: tuple[int, int] = (64, 48)):
        self._t = 0.0
        self._dt = decision_period_s
        self._size = image_size
        self.frames_rendered = 0

    @property
    def name(self) -> str:
        return "scripted-hand"

    @property
    def time_s(self) -> float:
        return self._t

    @property
    def decision_period_s(self) -> float:
        return self._dt

    @property
    def control_period_s(self) -> float:
        return 0.001

    def advance(self) -> None:
        self._t = round(self._t + self._dt, 9)

    def describe(self) -> Mapping[str, Sequence[str]]:
        return {"joints": JOINTS, "groups": ("feed_finger", "return_finger"),
                "fingertips": TIPS, "cameras": ("top",)}

    def joint_names(self, group: str | None = None) -> list[str]:
        return list(JOINTS)

    def joint_positions(self, group: str | None = None) -> np.ndarray:
        w = 8 * math.pi
        return np.array([0.2 + 0.1 * math.sin(w * self._t + math.pi),
                         1.2 + 0.3 * math.sin(w * self._t + math.pi / 2),
                         -0.3, 1.3])

    def joint_velocities(self, group: str | None = None) -> np.ndarray:
        return np.zeros(len(JOINTS))

    def joint_torques(self, group: str | None = None) -> np.ndarray:
        return 0.05 * self.joint_positions()

    def set_joint_targets(self, group: str, targets: np.ndarray) -> None:
        return None

    def set_joint_reference(self, group: str, reference: Callable[[float], np.ndarray]) -> None:
        return None

    def fingertip_pose(self, fingertip: str) -> Pose:
        q = self.joint_positions()
        offset = 0.0 if fingertip == "feed" else 0.12
        return Pose(np.array([offset + 0.065 * math.cos(q[0]), 0.055 * math.sin(q[1]), 0.01]))

    def fingertip_force(self, fingertip: str) -> np.ndarray:
        return np.array([0.0, 0.0, 1.0 + 0.5 * math.sin(4 * self._t)])

    def camera_frame(self, camera: str) -> Frame:
        self.frames_rendered += 1
        width, height = self._size
        image = np.full((height, width, 3), 40, dtype=np.uint8)
        x = int((self._t * 20) % (width - 8))
        image[10:20, x:x + 8] = (255, 200, 0)
        intrinsics = CameraIntrinsics(width, height, 50.0, 50.0, width / 2, height / 2,
                                      Pose(np.zeros(3)))
        return Frame(camera, self._t, image, intrinsics)


class StrokeParams(Params):
    duration_s: float = 0.2
    label: str = "stroke"


class Stroke(Primitive[StrokeParams]):
    """Move for a while, publishing a sheet count; succeed when the time is up."""

    def step(self) -> Status:
        self.context.signal("sheets_in_view", 1 + int(self.now * 10) % 2)
        self.context.signal("overlap_detected", float(int(self.now * 10) % 2))
        self.feedback_message = f"{self.now - self.started_at:.2f} s into the stroke"
        if self.now - self.started_at >= self.params.duration_s:
            return self.succeed("stroke done")
        return Status.RUNNING


class BlockedParams(Params):
    after_s: float = 0.05


class Blocked(Primitive[BlockedParams]):
    """A stroke that is always blocked: fails after a while with a reason."""

    def step(self) -> Status:
        if self.now - self.started_at >= self.params.after_s:
            return self.fail("stroke blocked by the case")
        return Status.RUNNING


class CornerParams(Params):
    within_mm: float = 5.0


class CornerNear(Condition[CornerParams]):
    """Holds once the (scripted) corner distance is below a bound."""

    def evaluate(self) -> tuple[bool, str]:
        distance = max(0.0, 30.0 - 60.0 * self.now)
        self.context.signal("corner_distance_mm", distance)
        return distance <= self.params.within_mm, f"corner at {distance:.1f} mm"


SPECS = {
    "stroke": NodeSpec("stroke", "primitive", Stroke, StrokeParams, "Move for a while."),
    "blocked": NodeSpec("blocked", "primitive", Blocked, BlockedParams, "Always blocked."),
    "corner_near": NodeSpec("corner_near", "condition", CornerNear, CornerParams,
                            "Corner near its target."),
}


def sample_tree() -> py_trees.trees.BehaviourTree:
    """stroke, then (blocked or stroke), then wait for the corner: about 0.5 s, with a failure."""
    fallback = py_trees.composites.Selector(
        "recover", memory=True,
        children=[Blocked("blocked", BlockedParams()), Stroke("stroke", StrokeParams(duration_s=0.1))],
    )
    root = py_trees.composites.Sequence(
        "task", memory=True,
        children=[Stroke("stroke", StrokeParams()), fallback,
                  py_trees.decorators.Retry("retry", CornerNear("corner", CornerParams()), 100)],
    )
    return py_trees.trees.BehaviourTree(root)


def run(tree: py_trees.trees.BehaviourTree, robot: HandArm, observers: Sequence[object],
        max_ticks: int = 1000, stop_after: int | None = None) -> RunContext:
    """The runner's loop: setup, started, tick/ticked/advance until done, finished."""
    context = RunContext(robot=robot, sheet=SheetSpec.square())
    tree.setup(context=context)
    for observer in observers:
        observer.started(tree, context, "sample")
    for tick in range(max_ticks):
        tree.tick()
        for observer in observers:
            observer.ticked(tree, context)
        if stop_after is not None and tick + 1 >= stop_after:
            return context
        if tree.root.status in (Status.SUCCESS, Status.FAILURE):
            break
        robot.advance()
    for observer in observers:
        observer.finished({"status": tree.root.status.value, "time_s": robot.time_s})
    return context
