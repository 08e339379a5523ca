"""One run of a task, from a file name to ``result.json``: what ``paperhand run`` and every
trial of ``paperhand batch`` do, so the two can never disagree."""

from __future__ import annotations

import json
import math
import os
import time
import traceback
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from paperhand.behaviours.context import RunContext
from paperhand.catalog import default_catalog
from paperhand.robots.interface import RobotFault
from paperhand.tasks.compiler import compile_task
from paperhand.tasks.diagnostics import TaskFileError
from paperhand.tasks.graph import TaskGraph
from paperhand.tasks.load import load_task, shipped_task, shipped_task_hint
from paperhand.tasks.observer import RunObserver
from paperhand.tasks.runner import run_tree
from paperhand.world.catalog import worlds

ObserverFactory = Callable[[Path], Sequence[RunObserver]]


class TaskNotFound(Exception):
    pass


def resolve_task(task: str) -> Path:
    """A path, or the name of a shipped task (``sheet-separation``)."""
    path = Path(task)
    if path.is_file():
        return path
    shipped = shipped_task(task)
    if shipped is not None:
        return shipped
    raise TaskNotFound(f"no task file '{task}' and no shipped task of that name; "
                       f"{shipped_task_hint(task)}")


def load(task: str, overrides: Mapping[str, str] | None = None) -> TaskGraph:
    return load_task(resolve_task(task), default_catalog(), overrides)


def _jsonable(value: Any) -> Any:
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def write_result(out_dir: Path, result: dict[str, Any]) -> Path:
    """Write ``result.json`` atomically, so a crash never leaves half a file."""
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / "result.json"
    tmp = path.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(_jsonable(result), indent=2, sort_keys=False) + "\n")
    os.replace(tmp, path)
    return path


def base_result(task: str, seed: int, status: str, reason: str) -> dict[str, Any]:
    return {"task": task, "status": status, "reason": reason, "seed": seed, "sim_time_s": 0.0,
            "wall_time_s": 0.0, "metrics": {}}


def run(
    task: str,
    seed: int = 0,
    out_dir: Path | None = None,
    overrides: Mapping[str, str] | None = None,
    observers: ObserverFactory | None = None,
    timeout_s: float | None = None,
) -> dict[str, Any]:
    """Run ``task`` once; returns the result and writes it to ``out_dir/result.json``.

    ``timeout_s`` replaces the task's own bound on robot time."""
    wall_start = time.perf_counter()
    try:
        graph = load(task, overrides)
    except TaskFileError as error:
        result = base_result(task, seed, "INVALID", str(error))
        if out_dir is not None:
            write_result(out_dir, result)
        return result
    spec = worlds().get(graph.world)
    result = base_result(graph.name, seed, "ERROR", "")
    result["params"] = graph.params
    if spec is None:
        result["reason"] = f"no world '{graph.world}' is implemented for robot '{graph.robot}'"
        if out_dir is not None:
            write_result(out_dir, result)
        return result
    world = None
    watchers: list[RunObserver] = []
    try:
        world = spec.build(graph.world_params, graph.sheet, seed)
        tree = compile_task(graph)
        context = RunContext(robot=world.robot, sheet=graph.sheet,
                             rng=np.random.default_rng(seed))
        watchers = list(observers(out_dir) if observers and out_dir is not None else ())
        bound = graph.timeout_s if timeout_s is None else timeout_s
        outcome = run_tree(tree, context, bound, graph.name, watchers)
        result.update(status=outcome.status, reason=outcome.reason, sim_time_s=outcome.sim_time_s,
                      ticks=outcome.ticks, primitive_durations_s=outcome.durations_s)
        result["metrics"] = {**context.signals, **_safe_metrics(world)}
    except RobotFault as fault:
        result.update(status="ERROR", reason=f"robot fault while building the world: {fault}")
    except Exception as error:  # a bug, not a user mistake: keep the result and the traceback
        result.update(status="ERROR", reason=f"internal error: {type(error).__name__}: {error}")
        if out_dir is not None:
            out_dir.mkdir(parents=True, exist_ok=True)
            (out_dir / "error.log").write_text(traceback.format_exc())
            result["reason"] += f" (traceback in {out_dir / 'error.log'})"
    finally:
        result["wall_time_s"] = time.perf_counter() - wall_start
        for watcher in watchers:
            watcher.finished(result)
        if world is not None:
            world.close()
    if out_dir is not None:
        write_result(out_dir, result)
    return result


def _safe_metrics(world: Any) -> dict[str, Any]:
    try:
        return dict(world.metrics())
    except RobotFault as fault:
        return {"metrics_error": str(fault)}
