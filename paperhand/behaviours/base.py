"""Base classes of paperhand behaviours, and their py_trees lifecycle.

py_trees calls, in this order:

| method | when | what a paperhand behaviour does there |
|---|---|---|
| ``setup(context=...)`` | once, before the first tick | keep the :class:`RunContext`; refuse a robot it cannot drive |
| ``initialise()`` | each time it starts (first tick after not RUNNING) | note the start time, send the first commands |
| ``update()`` | every tick while it runs | read sensors, adjust commands, return RUNNING/SUCCESS/FAILURE |
| ``terminate(status)`` | when it finishes or is interrupted (status INVALID) | leave the robot in a safe hold |

Timing uses ``self.now`` (the robot's clock), never the wall clock.
"""

from __future__ import annotations

from typing import Any, Generic, TypeVar

import py_trees
from py_trees.common import Status

from paperhand.behaviours.context import RunContext
from paperhand.robots.interface import HandArm

P = TypeVar("P")


class PrimitiveUnavailable(RuntimeError):
    """A behaviour was asked to run on a robot or world it has no implementation for."""


class Node(py_trees.behaviour.Behaviour, Generic[P]):
    """A behaviour with typed parameters and a run context."""

    robots: tuple[str, ...] = ()
    implemented: bool = True
    """False while only the parameters exist: validation refuses a task that uses it."""

    def __init__(self, name: str, params: P) -> None:
        super().__init__(name=name)
        self.params = params
        self._context: RunContext | None = None

    def setup(self, **kwargs: Any) -> None:
        context = kwargs.get("context")
        if not isinstance(context, RunContext):
            raise PrimitiveUnavailable(f"{self.name}: setup() needs context=RunContext(...)")
        if self.robots and context.robot.name not in self.robots:
            raise PrimitiveUnavailable(
                f"{self.name} runs on {', '.join(self.robots)}, not on {context.robot.name!r}"
            )
        self._context = context

    @property
    def context(self) -> RunContext:
        if self._context is None:
            raise PrimitiveUnavailable(f"{self.name} was ticked before setup(context=...)")
        return self._context

    @property
    def robot(self) -> HandArm:
        return self.context.robot

    @property
    def now(self) -> float:
        return self.context.robot.time_s

    def fail(self, reason: str) -> Status:
        """Finish with FAILURE and say why (the reason reaches the trace and the result)."""
        self.feedback_message = reason
        return Status.FAILURE

    def succeed(self, message: str = "") -> Status:
        self.feedback_message = message
        return Status.SUCCESS


_ENDINGS = {Status.SUCCESS: "succeeded", Status.FAILURE: "failed", Status.INVALID: "stopped"}


class Primitive(Node[P]):
    """A motion primitive: runs over many ticks and always ends, bounded in robot time.

    It reports ``started`` and ``succeeded``/``failed``/``stopped`` events to the run context,
    from which the runner measures per-primitive durations and traces build their event log.
    """

    max_duration_s: float = 30.0
    started_at: float = 0.0
    active: bool = False

    def initialise(self) -> None:
        self.started_at = self.now
        self.active = True
        self.context.event(self.name, "started", "")
        self.start()

    def stop(self, new_status: Status = Status.INVALID) -> None:
        super().stop(new_status)
        if self.active:
            self.active = False
            self.context.event(self.name, _ENDINGS.get(new_status, "stopped"),
                               self.feedback_message)

    def update(self) -> Status:
        if self.now - self.started_at > self.max_duration_s:
            return self.fail(f"did not finish within its own bound of {self.max_duration_s:g} s")
        return self.step()

    def start(self) -> None:
        """Send the first commands (called from ``initialise``)."""

    def step(self) -> Status:
        """One decision: read, command, and report (called from ``update``)."""
        raise NotImplementedError


class Condition(Node[P]):
    """A feedback condition: SUCCESS when it holds, FAILURE when not, evaluated in one tick."""

    def update(self) -> Status:
        holds, message = self.evaluate()
        self.feedback_message = message
        return Status.SUCCESS if holds else Status.FAILURE

    def evaluate(self) -> tuple[bool, str]:
        """Return whether the condition holds now and a message with the measured value."""
        raise NotImplementedError
