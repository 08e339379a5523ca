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
from paperhand.robots.interface_only import InterfaceOnly
from paperhand.tasks.compiler import compile_task
from paperhand.tasks.diagnostics import TaskFileError
from paperhand.tasks.graph import ConditionIR, TaskGraph
from paperhand.tasks.load import load_task, shipped_task, shipped_task_hint
from paperhand.tasks.observer import RunObserver
from paperhand.tasks.runner import run_tree
from paperhand.world.base import SimWorld, WorldParamError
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
    """``truth``: the simulator's ground truth, for evaluation only (never seen by behaviours);
    ``measured``: what the robot's own perception and sensors said (the run's signals)."""
    return {"task": task, "status": status, "reason": reason, "seed": seed, "sim_time_s": 0.0,
            "wall_time_s": 0.0, "truth": {}, "measured": {}}


def truth_success(world: SimWorld, conditions: Sequence[ConditionIR]) -> bool | None:
    """The task's success conditions judged by ground truth (:meth:`SimWorld.truth_check`):
    ``None`` when there are none, or when one that decides has no ground-truth counterpart."""
    if not conditions:
        return None
    return _all([_judge(world, c) for c in conditions])


def _judge(world: SimWorld, condition: ConditionIR) -> bool | None:
    if condition.kind == "leaf":
        if condition.spec is None or condition.params is None:
            return None
        return world.truth_check(condition.spec.name, condition.params)
    verdicts = [_judge(world, c) for c in condition.children]
    if condition.kind == "not":
        return None if verdicts[0] is None else not verdicts[0]
    if condition.kind == "any":
        if True in verdicts:
            return True
        return None if None in verdicts else False
    return _all(verdicts)


def _all(verdicts: Sequence[bool | None]) -> bool | None:
    if False in verdicts:
        return False
    return None if None in verdicts else True


def run(
    task: str,
    seed: int = 0,
    out_dir: Path | None = None,
    overrides: Mapping[str, str] | None = None,
    observers: ObserverFactory | None = None,
    timeout_s: float | None = None,
) -> dict[str, Any]:
    """Run ``task`` once; returns the result and writes it to ``out_dir/result.json``.

    Behaviours get the world's robot through :class:`InterfaceOnly`, never the backend.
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
        context = RunContext(robot=InterfaceOnly(world.robot), sheet=graph.sheet,
                             rng=np.random.default_rng(seed))
        watchers = list(observers(out_dir) if observers and out_dir is not None else ())
        bound = graph.timeout_s if timeout_s is None else timeout_s
        outcome = run_tree(tree, context, bound, graph.name, watchers)
        result.update(status=outcome.status, reason=outcome.reason, sim_time_s=outcome.sim_time_s,
                      ticks=outcome.ticks, primitive_durations_s=outcome.durations_s)
        result["measured"] = dict(context.signals)
        result["truth"] = _safe_truth(world, graph.success)
    except WorldParamError as error:
        result.update(status="INVALID", reason=f"world '{graph.world}': {error}")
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


def _safe_truth(world: SimWorld, success: Sequence[ConditionIR]) -> dict[str, Any]:
    try:
        return {"success": truth_success(world, success), **world.metrics()}
    except RobotFault as fault:
        return {"success": None, "truth_error": str(fault)}
