"""``timeout_s``: fail a subtree that has not finished after T seconds of robot time.

py_trees' own ``Timeout`` reads ``time.monotonic``; this one reads the robot's clock, so a run
is reproducible and a 2 s timeout means 2 s of simulated time however fast the computer is.

| child | elapsed < T | elapsed ≥ T |
|---|---|---|
| RUNNING | RUNNING | FAILURE (child stopped) |
| SUCCESS / FAILURE | same as child | same as child |
"""

from __future__ import annotations

from typing import Any

import py_trees
from py_trees.common import Status

from paperhand.behaviours.context import RunContext


class SimTimeout(py_trees.decorators.Decorator):
    def __init__(self, name: str, child: py_trees.behaviour.Behaviour, duration_s: float):
        super().__init__(name=name, child=child)
        self.duration_s = duration_s
        self.context: RunContext | None = None
        self.started_at = 0.0

    def setup(self, **kwargs: Any) -> None:
        self.context = kwargs.get("context")

    def _now(self) -> float:
        if self.context is None:
            raise RuntimeError(f"{self.name}: setup(context=...) was not called")
        return self.context.robot.time_s

    def initialise(self) -> None:
        self.started_at = self._now()

    def update(self) -> Status:
        elapsed = self._now() - self.started_at
        if self.decorated.status == Status.RUNNING and elapsed >= self.duration_s:
            self.feedback_message = f"timed out after {self.duration_s:g} s of robot time"
            if self.context is not None:
                self.context.event(self.name, "failed", self.feedback_message)
            return Status.FAILURE
        self.feedback_message = f"{elapsed:.2f} / {self.duration_s:g} s"
        return self.decorated.status
