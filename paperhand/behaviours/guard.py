"""``guard``: a reactive condition, re-checked every tick while its body runs.

Children: the condition, then the body.

| condition this tick | body | guard |
|---|---|---|
| FAILURE | (stopped if it was running) | FAILURE |
| SUCCESS | RUNNING / SUCCESS / FAILURE | same as body |
"""

from __future__ import annotations

from collections.abc import Iterator

import py_trees
from py_trees.common import Status


class Guard(py_trees.composites.Composite):
    explains_failure = True

    def __init__(
        self, name: str, condition: py_trees.behaviour.Behaviour, body: py_trees.behaviour.Behaviour
    ):
        super().__init__(name, [condition, body])
        self.condition = condition
        self.body = body

    def tick(self) -> Iterator[py_trees.behaviour.Behaviour]:
        if self.status != Status.RUNNING:
            for child in self.children:
                if child.status != Status.INVALID:
                    child.stop(Status.INVALID)
            self.feedback_message = ""  # a broken guard's reason belongs to the previous run
            self.initialise()
        self.current_child = self.condition
        yield from self.condition.tick()
        if self.condition.status != Status.SUCCESS:
            self.feedback_message = f"guard broke: {self.condition.feedback_message}"
            if self.body.status == Status.RUNNING:
                self.body.stop(Status.INVALID)
            self.stop(Status.FAILURE)
            yield self
            return
        self.current_child = self.body
        yield from self.body.tick()
        if self.body.status == Status.RUNNING:
            self.status = Status.RUNNING
        else:
            self.stop(self.body.status)
        yield self
