"""The per-run context every behaviour receives in ``setup(context=...)``.

py_trees passes keyword arguments of ``BehaviourTree.setup`` to each behaviour's ``setup``;
paperhand passes one :class:`RunContext`. It replaces py_trees' global blackboard: what one
behaviour perceives and another uses lives in ``memory`` of *this* run, under keys documented
by the module that writes them, so two runs in one process never share state.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from paperhand.robots.interface import HandArm
from paperhand.sheet import SheetSpec

EventSink = Callable[[str, str, str], None]
"""(node name, event kind, message) -> None; e.g. ("feed#3", "failed", "stroke blocked")."""


def _ignore_event(node: str, kind: str, message: str) -> None:
    return None


@dataclass
class RunContext:
    """The robot, the workpiece, randomness and shared percepts of one run."""

    robot: HandArm
    sheet: SheetSpec
    rng: np.random.Generator = field(default_factory=lambda: np.random.default_rng(0))
    memory: dict[str, Any] = field(default_factory=dict)
    signals: dict[str, float] = field(default_factory=dict)
    on_event: EventSink = _ignore_event

    def signal(self, name: str, value: float) -> None:
        """Publish a measured value (sheet count, corner error) for traces and plots."""
        self.signals[name] = float(value)

    def event(self, node: str, kind: str, message: str = "") -> None:
        self.on_event(node, kind, message)
