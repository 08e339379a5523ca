"""Hooks through which traces, live views and videos watch a run without changing it.

The runner calls every observer once at the start, after every tick, and once at the end.
Observers must not command the robot; they may read it, the tree and the context.
"""

from __future__ import annotations

from typing import Any, Protocol

import py_trees

from paperhand.behaviours.context import RunContext


class ObserverRefused(ValueError):
    """An observer cannot do what the command line asked of it (film a camera the robot does
    not have): the run is INVALID (exit 2), not an ERROR of the robot."""


class RunObserver(Protocol):
    def started(self, tree: py_trees.trees.BehaviourTree, context: RunContext, task: str) -> None:
        """Before the first tick; the tree is set up and the robot is at time 0."""

    def ticked(self, tree: py_trees.trees.BehaviourTree, context: RunContext) -> None:
        """After each tick, before the robot advances one decision period."""

    def finished(self, result: dict[str, Any]) -> None:
        """After the last tick, with the result that goes to ``result.json``."""
