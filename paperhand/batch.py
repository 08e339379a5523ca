"""``paperhand batch``: independent seeds in parallel processes, through the same
:func:`paperhand.session.run` as ``paperhand run``, with a progress bar and a summary."""

from __future__ import annotations

import json
import math
import statistics
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from pathlib import Path
from typing import Any

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn
from rich.table import Table

TABLE4 = ("truth.corner_error_mm", "measured.corner_error_vision_mm")


def _trial(task: str, seed: int, directory: str, overrides: dict[str, str]) -> dict[str, Any]:
    from paperhand.session import run

    return run(task, seed, Path(directory), overrides)


def _numbers(rows: list[dict[str, Any]]) -> dict[str, list[float]]:
    columns: dict[str, list[float]] = {}
    for row in rows:
        values = {f"{section}.{key}": value for section in ("truth", "measured")
                  for key, value in row.get(section, {}).items()}
        values.update(sim_time_s=row.get("sim_time_s"), wall_time_s=row.get("wall_time_s"))
        for key, value in values.items():
            if isinstance(value, bool):
                value = float(value)
            if isinstance(value, int | float) and math.isfinite(value):
                columns.setdefault(key, []).append(float(value))
    return columns


def summarise(rows: list[dict[str, Any]]) -> dict[str, Any]:
    statuses: dict[str, int] = {}
    for row in rows:
        statuses[row["status"]] = statuses.get(row["status"], 0) + 1
    metrics = {}
    for key, values in _numbers(rows).items():
        metrics[key] = {
            "n": len(values), "mean": statistics.fmean(values),
            "std": statistics.pstdev(values) if len(values) > 1 else 0.0,
            "min": min(values), "max": max(values),
        }
    trials = len(rows)
    return {"trials": trials, "statuses": statuses,
            "success_rate": statuses.get("SUCCESS", 0) / trials if trials else 0.0,
            "metrics": metrics}


def summary_tables(summary: dict[str, Any]) -> list[Table]:
    head = Table(title="batch")
    for column in ("trials", "successes", "success rate", "statuses"):
        head.add_column(column)
    head.add_row(str(summary["trials"]), str(summary["statuses"].get("SUCCESS", 0)),
                 f"{100 * summary['success_rate']:.0f} %",
                 ", ".join(f"{k} {v}" for k, v in sorted(summary["statuses"].items())))
    tables = [head]
    fold = {k: v for k, v in summary["metrics"].items() if k in TABLE4}
    if fold:
        table4 = Table(title="corner error (Namiki & Yokosawa Table 4 layout)")
        for column in ("metric", "trials", "successes", "max [mm]", "min [mm]", "mean [mm]"):
            table4.add_column(column)
        for key, stats in fold.items():
            table4.add_row(key, str(summary["trials"]), str(summary["statuses"].get("SUCCESS", 0)),
                           f"{stats['max']:.2f}", f"{stats['min']:.2f}", f"{stats['mean']:.2f}")
        tables.append(table4)
    metrics = Table(title="metrics over trials")
    for column in ("metric", "n", "mean", "std", "min", "max"):
        metrics.add_column(column)
    for key, stats in sorted(summary["metrics"].items()):
        metrics.add_row(key, str(stats["n"]), *(f"{stats[s]:.3f}" for s in
                                                ("mean", "std", "min", "max")))
    tables.append(metrics)
    return tables


def run_batch(
    task: str, trials: int, workers: int, directory: Path, first_seed: int,
    overrides: dict[str, str], out: Console, err: Console,
) -> int:
    directory.mkdir(parents=True, exist_ok=True)
    rows_path = directory / "trials.jsonl"
    rows: list[dict[str, Any]] = []
    seeds = list(range(first_seed, first_seed + trials))
    interrupted = False
    progress = Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                        TextColumn("{task.fields[info]}"), TimeElapsedColumn(), console=err)
    with rows_path.open("w") as sink, progress, ProcessPoolExecutor(max_workers=workers) as pool:
        bar = progress.add_task(f"{task} ×{trials}", total=trials, info="")
        pending: dict[Future[dict[str, Any]], int] = {
            pool.submit(_trial, task, seed, str(directory / f"seed-{seed:04d}"), overrides): seed
            for seed in seeds
        }
        try:
            while pending:
                done, _ = wait(pending, return_when=FIRST_COMPLETED)
                for future in done:
                    seed = pending.pop(future)
                    try:
                        row = future.result()
                    except Exception as error:  # a crashed worker is an ERROR row, not a crash
                        row = {"task": task, "seed": seed, "status": "ERROR",
                               "reason": f"worker crashed: {error!r}", "truth": {},
                               "measured": {}}
                    rows.append(row)
                    sink.write(json.dumps(row) + "\n")
                    sink.flush()
                    ok = sum(r["status"] == "SUCCESS" for r in rows)
                    progress.update(bar, advance=1, info=f"{ok} succeeded")
        except KeyboardInterrupt:
            interrupted = True
            for future in pending:
                future.cancel()
            pool.shutdown(wait=False, cancel_futures=True)
    summary = summarise(rows)
    summary.update(task=task, seeds=seeds, interrupted=interrupted)
    (directory / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    for table in summary_tables(summary):
        out.print(table)
    err.print(f"rows: {rows_path}  summary: {directory / 'summary.json'}", markup=False)
    if interrupted:
        err.print(f"interrupted: kept {len(rows)} finished trials", markup=False)
        return 130
    return 0 if summary["statuses"].get("SUCCESS", 0) == trials else 1
