"""Tick a compiled tree against a robot until it finishes, fails, faults or runs out of time.

One loop iteration is one decision: tick the tree, let observers look, then let the robot run
its controllers for one decision period. Time is the robot's; the wall clock is only measured
for the report.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import py_trees
from py_trees.common import Status

from paperhand.behaviours.base import PrimitiveUnavailable
from paperhand.behaviours.context import RunContext
from paperhand.robots.interface import RobotError, RobotFault
from paperhand.tasks.observer import ObserverRefused, RunObserver


@dataclass
class RunOutcome:
    status: str
    reason: str
    sim_time_s: float
    wall_time_s: float
    ticks: int
    durations_s: dict[str, float] = field(default_factory=dict)


class _Durations:
    """Robot time spent in each primitive (by node name), summed over its executions."""

    def __init__(self) -> None:
        self.totals: dict[str, float] = {}
        self.started: dict[str, float] = {}

    def sink(self, robot_time: Any) -> Any:
        def on_event(node: str, kind: str, message: str) -> None:
            now = robot_time()
            if kind == "started":
                self.started[node] = now
            elif node in self.started:
                self.totals[node] = self.totals.get(node, 0.0) + now - self.started.pop(node)

        return on_event

    def close(self, now: float) -> None:
        for node, start in self.started.items():
            self.totals[node] = self.totals.get(node, 0.0) + now - start
        self.started.clear()


def _failure_reason(tree: py_trees.trees.BehaviourTree) -> str:
    """Follow the failed children down from the root; report the deepest one that says why.

    Composites that word their own failure (``explains_failure``) end the descent.
    """
    node = tree.root
    reason = f"{node.name}: {node.feedback_message or 'failed'}"
    while node.children and not getattr(node, "explains_failure", False):
        failed = [c for c in node.children if c.status == Status.FAILURE]
        if not failed:
            break
        node = failed[-1]
        if node.feedback_message:
            reason = f"{node.name}: {node.feedback_message}"
    return reason


def _running_leaves(root: py_trees.behaviour.Behaviour) -> list[str]:
    """The running nodes that have no running child: what the robot was doing."""
    return [node.name for node in root.iterate() if node.status == Status.RUNNING
            and not any(child.status == Status.RUNNING for child in node.children)]


def run_tree(
    tree: py_trees.trees.BehaviourTree,
    context: RunContext,
    timeout_s: float,
    task: str,
    observers: Sequence[RunObserver] = (),
) -> RunOutcome:
    robot = context.robot
    durations = _Durations()
    record = durations.sink(lambda: robot.time_s)
    previous = context.on_event

    def on_event(node: str, kind: str, message: str) -> None:
        record(node, kind, message)
        previous(node, kind, message)

    context.on_event = on_event
    wall_start = time.perf_counter()
    status, reason = "ERROR", ""
    try:
        tree.setup(context=context)
        for observer in observers:
            observer.started(tree, context, task)
        while True:
            tree.tick()
            for observer in observers:
                observer.ticked(tree, context)
            root = tree.root.status
            if root == Status.SUCCESS:
                status, reason = "SUCCESS", "every step and success check passed"
                break
            if root == Status.FAILURE:
                status, reason = "FAILURE", _failure_reason(tree)
                break
            if robot.time_s >= timeout_s:
                running = _running_leaves(tree.root)
                tree.root.stop(Status.INVALID)
                status, reason = "FAILURE", f"task timeout_s of {timeout_s:g} s reached"
                if running:
                    reason += f" while running {' | '.join(running)}"
                break
            robot.advance()
    except ObserverRefused as refusal:
        status, reason = "INVALID", str(refusal)
    except RobotFault as fault:
        status, reason = "ERROR", f"robot fault: {fault.reason} at t={fault.time_s:.3f} s"
    except (PrimitiveUnavailable, RobotError) as error:
        status, reason = "ERROR", str(error)
    except KeyboardInterrupt:
        tree.root.stop(Status.INVALID)
        status, reason = "ERROR", f"interrupted by the user at t={robot.time_s:.3f} s"
    durations.close(robot.time_s)
    return RunOutcome(status, reason, robot.time_s, time.perf_counter() - wall_start,
                      tree.count, durations.totals)
