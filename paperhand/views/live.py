"""The live terminal view: the tree with statuses, robot time, real-time factor, primitive.

Redraws at most ``redraw_hz`` times per wall-clock second whatever the tick rate, so the view
costs a few percent of a run. (Wall time is used for the redraw rate and the real-time
factor only; nothing the run does depends on it.)
"""

from __future__ import annotations

import time
from typing import Any

import py_trees
from py_trees.common import Status
from rich.console import Console, Group
from rich.live import Live
from rich.text import Text
from rich.tree import Tree

from paperhand.behaviours.context import RunContext
from paperhand.trace.node_ids import root_of
from paperhand.views.active import active_primitives

STYLE = {
    Status.RUNNING: ("●", "bold yellow"),
    Status.SUCCESS: ("✔", "green"),
    Status.FAILURE: ("✘", "bold red"),
    Status.INVALID: ("·", "dim"),
}


def _label(node: py_trees.behaviour.Behaviour) -> Text:
    mark, style = STYLE[node.status]
    text = Text(f"{mark} {node.name}", style=style)
    if node.feedback_message and node.status in (Status.RUNNING, Status.FAILURE):
        text.append(f"  {node.feedback_message}", style="dim italic")
    return text


def tree_renderable(root: py_trees.behaviour.Behaviour) -> Tree:
    """A rich tree of a py_trees tree, coloured by status."""
    view = Tree(_label(root), guide_style="dim")

    def add(branch: Tree, node: py_trees.behaviour.Behaviour) -> None:
        for child in node.children:
            add(branch.add(_label(child)), child)

    add(view, root)
    return view


class LiveView:
    """Run observer drawing the tree in the terminal while the run goes."""

    def __init__(self, console: Console | None = None, redraw_hz: float = 4.0) -> None:
        self.console = console or Console()
        self.min_interval_s = 1.0 / redraw_hz
        self.redraws = 0
        self._live: Live | None = None
        self._last_view = Group()

    def started(self, tree: py_trees.trees.BehaviourTree, context: RunContext, task: str) -> None:
        self._task = task
        self._ticks = 0
        self._wall_start = time.perf_counter()
        self._sim_start = context.robot.time_s
        self._last_redraw = -float("inf")
        self._live = Live(console=self.console, auto_refresh=False, transient=False)
        self._live.start()
        self._watched = (tree, context)
        self._redraw(tree, context)

    def ticked(self, tree: py_trees.trees.BehaviourTree, context: RunContext) -> None:
        self._ticks += 1
        self._watched = (tree, context)
        if time.perf_counter() - self._last_redraw >= self.min_interval_s:
            self._redraw(tree, context)

    def finished(self, result: dict[str, Any]) -> None:
        if self._live is None:
            return
        self._redraw(*self._watched)
        line = Text(f"{self._task}: {result.get('status', '')}", style="bold")
        if result.get("reason"):
            line.append(f"  {result['reason']}", style="red")
        self._live.update(Group(self._last_view, line), refresh=True)
        self._live.stop()
        self._live = None

    def _redraw(self, tree: py_trees.trees.BehaviourTree, context: RunContext) -> None:
        assert self._live is not None
        now = time.perf_counter()
        sim = context.robot.time_s - self._sim_start
        wall = now - self._wall_start
        factor = f"{sim / wall:.2f}" if wall > 0 else "-"
        header = Text.assemble(
            (self._task, "bold"), f"   t = {context.robot.time_s:7.3f} s   ",
            f"real-time factor {factor}   tick {self._ticks}   ",
            ("running: ", "dim"), (active_primitives(tree) or "-", "yellow"),
        )
        self._last_view = Group(header, tree_renderable(root_of(tree)))
        self._live.update(self._last_view, refresh=True)
        self._last_redraw = now
        self.redraws += 1
