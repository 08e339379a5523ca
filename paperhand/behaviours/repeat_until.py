"""``repeat``: run a body again and again until a condition holds, or a number of times.

Children: the body (a sequence) and, in ``until`` mode, the condition. The condition is checked
after each complete pass of the body (do-while); a new pass starts on the next tick, so the
robot advances at least one decision period per pass.

| body | until-mode | count-mode |
|---|---|---|
| RUNNING | RUNNING | RUNNING |
| FAILURE | FAILURE | FAILURE |
| SUCCESS | holds → SUCCESS; else next pass (FAILURE after ``max_iterations``) | SUCCESS after ``count`` passes |
"""

from __future__ import annotations

from collections.abc import Iterator

import py_trees
from py_trees.common import Status


class RepeatUntil(py_trees.composites.Composite):
    explains_failure = True

    def __init__(
        self,
        name: str,
        body: py_trees.behaviour.Behaviour,
        condition: py_trees.behaviour.Behaviour | None = None,
        count: int | None = None,
        max_iterations: int = 1000,
    ):
        children = [body] if condition is None else [body, condition]
        super().__init__(name, children)
        if (condition is None) == (count is None):
            raise ValueError("RepeatUntil needs exactly one of condition and count")
        self.body = body
        self.condition = condition
        self.count = count
        self.max_iterations = max_iterations
        self.passes = 0

    def tick(self) -> Iterator[py_trees.behaviour.Behaviour]:
        if self.status != Status.RUNNING:
            for child in self.children:
                if child.status != Status.INVALID:
                    child.stop(Status.INVALID)
            self.passes = 0
            self.initialise()
        elif self.body.status != Status.RUNNING:
            self.body.stop(Status.INVALID)
        self.current_child = self.body
        yield from self.body.tick()
        outcome = self._after_body()
        if outcome == Status.RUNNING:
            self.status = Status.RUNNING
        else:
            self.stop(outcome)
        yield self

    def _after_body(self) -> Status:
        if self.body.status != Status.SUCCESS:
            return self.body.status
        self.passes += 1
        if self.condition is not None:
            self.current_child = self.condition
            for _ in self.condition.tick():
                pass
            if self.condition.status == Status.SUCCESS:
                self.feedback_message = f"condition held after {self.passes} passes"
                return Status.SUCCESS
            if self.passes >= self.max_iterations:
                self.feedback_message = (
                    f"condition did not hold in {self.max_iterations} passes (max_iterations)"
                )
                return Status.FAILURE
        elif self.count is not None and self.passes >= self.count:
            self.feedback_message = f"done {self.passes} passes"
            return Status.SUCCESS
        self.feedback_message = f"pass {self.passes} done"
        return Status.RUNNING
