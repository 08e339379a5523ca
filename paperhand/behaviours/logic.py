"""``not``, ``all`` and ``any`` over conditions, evaluated within one tick.

| node | SUCCESS when |
|---|---|
| Not(c) | c fails |
| All(c…) | every c succeeds (stops at the first failure) |
| Any(c…) | one c succeeds (stops at the first success) |
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence

import py_trees
from py_trees.common import Status


def _evaluate(child: py_trees.behaviour.Behaviour) -> Status:
    for _ in child.tick():
        pass
    return child.status


class _Combinator(py_trees.composites.Composite):
    def __init__(self, name: str, children: Sequence[py_trees.behaviour.Behaviour]):
        super().__init__(name, list(children))

    def outcome(self) -> Status:
        raise NotImplementedError

    def tick(self) -> Iterator[py_trees.behaviour.Behaviour]:
        if self.status != Status.RUNNING:
            self.initialise()
        self.stop(self.outcome())
        yield self


class Not(_Combinator):
    def outcome(self) -> Status:
        child = self.children[0]
        status = _evaluate(child)
        self.feedback_message = child.feedback_message
        return Status.SUCCESS if status == Status.FAILURE else Status.FAILURE


class All(_Combinator):
    def outcome(self) -> Status:
        for child in self.children:
            if _evaluate(child) != Status.SUCCESS:
                self.feedback_message = f"{child.name}: {child.feedback_message}"
                return Status.FAILURE
        return Status.SUCCESS


class Any(_Combinator):
    def outcome(self) -> Status:
        for child in self.children:
            if _evaluate(child) == Status.SUCCESS:
                self.feedback_message = f"{child.name}: {child.feedback_message}"
                return Status.SUCCESS
        return Status.FAILURE
