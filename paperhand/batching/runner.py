"""Running a batch: start the seeds that have no finished trial, at most ``workers`` at a time,
publish each finished trial folder, append its row, and retry a trial whose worker died."""

from __future__ import annotations

import math
import statistics
import time
from collections import deque
from dataclasses import dataclass
from typing import Any

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

from paperhand.batching.engine import Ended, Engine, Job
from paperhand.batching.folder import BatchFolder
from paperhand.batching.provenance import source_version
from paperhand.batching.table import batch_table, to_markdown
from paperhand.batching.task_metrics import measured, truth
from paperhand.batching.trial import TrialSpec

POLL_S = 0.5


class MixedVersions(Exception):
    pass


@dataclass(frozen=True)
class Settings:
    workers: int
    retries: int


def check_same_version(plan: dict[str, Any], task_hash: str, allow_mixed: bool) -> None:
    """Refuse to add trials of another commit or task version to a batch, unless allowed."""
    if allow_mixed:
        return
    first = plan["runs"][0] if plan.get("runs") else {}
    commit = source_version()["commit"]
    if first.get("commit") != commit:
        raise MixedVersions(
            f"the batch was started on commit {first.get('commit')} and this is {commit}; "
            "check that commit out to resume, or pass --allow-mixed to mix versions")
    if plan["task_hash"] != task_hash:
        raise MixedVersions(
            f"the task file {plan['task_file']} changed since the batch started; restore it, "
            "or pass --allow-mixed to mix versions")


def _death_row(plan: dict[str, Any], ended: Ended, run: int, wall_s: float) -> dict[str, Any]:
    return {"task": plan["task_name"], "status": "ERROR", "reason": ended.death,
            "seed": ended.job.spec.seed, "sim_time_s": 0.0, "wall_time_s": wall_s,
            "metrics": {}, "attempt": ended.job.attempt, "run": run}


def run_batch(folder: BatchFolder, plan: dict[str, Any], engine: Engine, settings: Settings,
              out: Console, err: Console) -> int:
    run = len(plan["runs"])
    plan["runs"].append({**source_version(), "engine": engine.describe(),
                         "workers": settings.workers, "retries": settings.retries,
                         "started_unix_s": time.time()})
    folder.write_plan(plan)
    folder.clear_staging()
    _recover_unlisted_rows(folder, plan)
    todo = deque((seed, 1) for seed in plan["seeds"] if folder.finished(seed) is None)
    started: dict[int, float] = {}
    interrupted = False
    progress = Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                        TextColumn("{task.fields[info]}"), TimeElapsedColumn(), console=err)
    try:
        with progress:
            bar = progress.add_task(f"{plan['task_name']} ×{len(todo)}", total=len(todo), info="")
            while todo or engine.running():
                while todo and engine.running() < settings.workers:
                    seed, attempt = todo.popleft()
                    spec = TrialSpec(plan["task"], seed, plan["overrides"], plan["trace"])
                    engine.start(Job(spec, attempt, folder.fresh_staging(seed)))
                    started[seed] = time.perf_counter()
                for ended in engine.wait(POLL_S):
                    seed = ended.job.spec.seed
                    if ended.result is None:
                        folder.append_row(_death_row(plan, ended, run,
                                                     time.perf_counter() - started[seed]))
                        if ended.job.attempt <= settings.retries:
                            todo.appendleft((seed, ended.job.attempt + 1))
                            err.print(f"seed {seed}: {ended.death}; retrying", markup=False)
                            continue
                    else:
                        folder.publish(seed)
                        folder.append_row({**ended.result, "attempt": ended.job.attempt,
                                           "run": run})
                    ok = sum(row["status"] == "SUCCESS" for row in folder.rows())
                    progress.update(bar, advance=1, info=f"{ok} succeeded")
    except KeyboardInterrupt:
        interrupted = True
    finally:
        engine.shutdown()
        folder.clear_staging()
    rows = folder.rows()
    summary = summarise(rows, plan, interrupted)
    folder.write_summary(summary)
    if rows:
        out.print(to_markdown(batch_table(rows)), markup=False)
    err.print(f"rows: {folder.rows_path}  summary: {folder.directory / 'summary.json'}",
              markup=False)
    if interrupted:
        left = sum(folder.finished(seed) is None for seed in plan["seeds"])
        err.print(f"interrupted: {left} seeds left; continue with "
                  f"paperhand batch --resume {folder.directory}", markup=False)
        return 130
    return 0 if all(row["status"] == "SUCCESS" for row in rows) and len(rows) == len(
        plan["seeds"]) else 1


def _recover_unlisted_rows(folder: BatchFolder, plan: dict[str, Any]) -> None:
    """A batch killed between publishing a trial and writing its row gets the row now."""
    listed = {row["seed"]: row for row in folder.rows()}
    for seed in plan["seeds"]:
        result = folder.finished(seed)
        row = listed.get(seed)
        if result is not None and (row is None or row.get("wall_time_s") != result["wall_time_s"]):
            folder.append_row({**result, "attempt": 0, "run": len(plan["runs"]) - 1})


def _numbers(rows: list[dict[str, Any]]) -> dict[str, list[float]]:
    columns: dict[str, list[float]] = {}
    for row in rows:
        values = {**measured(row), **truth(row), "sim_time_s": row.get("sim_time_s"),
                  "wall_time_s": row.get("wall_time_s")}
        for key, value in values.items():
            if isinstance(value, bool):
                value = float(value)
            if isinstance(value, int | float) and math.isfinite(value):
                columns.setdefault(key, []).append(float(value))
    return columns


def summarise(rows: list[dict[str, Any]], plan: dict[str, Any], interrupted: bool) -> dict[str, Any]:
    """``summary.json``: the table, provenance, and every trial's times."""
    metrics = {key: {"n": len(values), "mean": statistics.fmean(values),
                     "std": statistics.pstdev(values) if len(values) > 1 else 0.0,
                     "min": min(values), "max": max(values)}
               for key, values in _numbers(rows).items()}
    runs = plan["runs"]
    commits = {run_["commit"] for run_ in runs}
    return {
        **batch_table(rows),
        "task_file": plan["task_file"], "task_hash": plan["task_hash"],
        "overrides": plan["overrides"], "seeds": plan["seeds"],
        "commit": runs[-1]["commit"], "dirty": any(run_["dirty"] for run_ in runs),
        "mixed_versions": len(commits) > 1, "engine": runs[-1]["engine"], "runs": runs,
        "interrupted": interrupted,
        "per_trial": {str(row["seed"]): {"status": row["status"], "attempt": row.get("attempt"),
                                         "wall_time_s": row.get("wall_time_s"),
                                         "sim_time_s": row.get("sim_time_s"),
                                         "commit": runs[row.get("run", -1)]["commit"]}
                      for row in rows},
        "metrics_over_trials": metrics,
    }
