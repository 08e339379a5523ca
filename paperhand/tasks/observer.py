"""Hooks through which traces, live views and videos watch a run without changing it.

The runner calls every observer once at the start, after every tick, and once at the end.
Observers must not command the robot; they may read it, the tree and the context.
"""

from __future__ import annotations

from typing import Any, Protocol

import py_trees

from paperhand.behaviours.context import RunContext


class RunObserver(Protocol):
    def started(self, tree: py_trees.trees.BehaviourTree, context: RunContext, task: str) -> None:
        """Before the first tick; the tree is set up and the robot is at time 0."""

    def ticked(self, tree: py_trees.trees.BehaviourTree, context: RunContext) -> None:
        """After each tick, before the robot advances one decision period."""

    def finished(self, result: dict[str, Any]) -> None:
        """After the last tick, with the result that goes to ``result.json``."""
