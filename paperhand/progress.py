"""A progress bar in robot time for long runs, on stderr, throttled in wall time."""

from __future__ import annotations

import time
from typing import Any

import py_trees
from rich.console import Console
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

from paperhand.behaviours.context import RunContext
from paperhand.views.active import active_primitives


class ProgressObserver:
    """Shows simulated time against the task's timeout, the real-time factor and the primitive."""

    def __init__(self, timeout_s: float, console: Console, redraw_hz: float = 4.0) -> None:
        self.timeout_s = timeout_s
        self.period = 1.0 / redraw_hz
        self.progress = Progress(
            TextColumn("{task.description}"), BarColumn(), TextColumn("{task.fields[info]}"),
            TimeElapsedColumn(), console=console, transient=True,
        )
        self.task_id: Any = None
        self.last = 0.0
        self.wall_start = 0.0

    def started(self, tree: py_trees.trees.BehaviourTree, context: RunContext, task: str) -> None:
        self.wall_start = time.perf_counter()
        self.progress.start()
        self.task_id = self.progress.add_task(task, total=self.timeout_s, info="")

    def ticked(self, tree: py_trees.trees.BehaviourTree, context: RunContext) -> None:
        now = time.perf_counter()
        if now - self.last < self.period:
            return
        self.last = now
        sim = context.robot.time_s
        factor = sim / max(now - self.wall_start, 1e-9)
        info = f"t={sim:6.2f} s  ×{factor:4.2f} real time  {active_primitives(tree)[:40]}"
        self.progress.update(self.task_id, completed=sim, info=info)

    def finished(self, result: dict[str, Any]) -> None:
        self.progress.stop()
