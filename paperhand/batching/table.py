"""``paperhand table``: a batch summarised the way the seeds report trials: successes with a
95 % Wilson interval, the error metric's max/min/mean by ground truth and by vision, and how
often vision's verdict and ground truth's disagree."""

from __future__ import annotations

import csv
import io
import json
import math
import statistics
from typing import Any

from paperhand.batching.task_metrics import ErrorMetric, error_metrics, measured, number, truth

Z_95 = 1.959963984540054
FORMATS = ("markdown", "csv", "json")


def wilson_interval(successes: int, trials: int, z: float = Z_95) -> tuple[float, float]:
    """Wilson score interval of a success rate (sound at 0 % and 100 %, unlike p ± z·se)."""
    if trials == 0:
        return 0.0, 1.0
    p = successes / trials
    centre = (p + z * z / (2 * trials)) / (1 + z * z / trials)
    half = z * math.sqrt(p * (1 - p) / trials + z * z / (4 * trials * trials)) / (1 + z * z / trials)
    return max(0.0, centre - half), min(1.0, centre + half)


def _stats(values: list[float]) -> dict[str, float] | None:
    if not values:
        return None
    return {"n": len(values), "max": max(values), "min": min(values),
            "mean": statistics.fmean(values)}


def _metric_entry(metric: ErrorMetric, rows: list[dict[str, Any]]) -> dict[str, Any]:
    by_truth = [v for row in rows if (v := number(truth(row), metric.truth_key)) is not None]
    by_vision = [v for row in rows if (v := number(measured(row), metric.measured_key)) is not None]
    return {"label": metric.label, "unit": metric.unit, "truth_key": metric.truth_key,
            "measured_key": metric.measured_key, "truth": _stats(by_truth),
            "vision": _stats(by_vision)}


def _agreement(metric: ErrorMetric, rows: list[dict[str, Any]]) -> dict[str, int] | None:
    pairs = [(row["status"] == "SUCCESS", verdict) for row in rows
             if row.get("status") in ("SUCCESS", "FAILURE")
             and (verdict := metric.truth_success(row)) is not None]
    if not pairs:
        return None
    return {"compared": len(pairs),
            "false_successes": sum(seen and not real for seen, real in pairs),
            "false_failures": sum(real and not seen for seen, real in pairs)}


def batch_table(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """The table's numbers from the latest row of each seed."""
    trials = len(rows)
    successes = sum(row.get("status") == "SUCCESS" for row in rows)
    low, high = wilson_interval(successes, trials)
    metrics = error_metrics(rows)
    statuses: dict[str, int] = {}
    for row in rows:
        statuses[row.get("status", "?")] = statuses.get(row.get("status", "?"), 0) + 1
    return {
        "task": rows[0].get("task") if rows else None,
        "trials": trials, "successes": successes, "statuses": statuses,
        "success_rate": successes / trials if trials else 0.0, "wilson_95": [low, high],
        "metrics": [_metric_entry(metric, rows) for metric in metrics],
        "vision_vs_truth": _agreement(metrics[0], rows) if metrics else None,
    }


def _number(value: float) -> str:
    return str(int(value)) if float(value).is_integer() else f"{value:.3f}"


def _metric_lines(table: dict[str, Any]) -> list[list[str]]:
    lines = []
    for entry in table["metrics"]:
        for by in ("truth", "vision"):
            stats = entry[by]
            if stats is not None:
                lines.append([entry["label"], "ground truth" if by == "truth" else "vision",
                              entry["unit"], str(stats["n"]), _number(stats["max"]),
                              _number(stats["min"]), _number(stats["mean"])])
    return lines


def to_markdown(table: dict[str, Any], title: bool = True) -> str:
    low, high = table["wilson_95"]
    statuses = ", ".join(f"{k} {v}" for k, v in sorted(table["statuses"].items()))
    out = [f"**{table['task']}**", ""] if title else []
    out += ["| trials | successes | success rate | 95 % Wilson interval | statuses |",
           "|---|---|---|---|---|",
           f"| {table['trials']} | {table['successes']} | {100 * table['success_rate']:.0f} % "
           f"| {100 * low:.0f}–{100 * high:.0f} % | {statuses} |"]
    lines = _metric_lines(table)
    if lines:
        out += ["", "| metric | by | unit | n | max | min | mean |", "|---|---|---|---|---|---|---|"]
        out += ["| " + " | ".join(line) + " |" for line in lines]
    agreement = table["vision_vs_truth"]
    if agreement:
        out += ["", f"Vision against ground truth over {agreement['compared']} trials: "
                f"{agreement['false_successes']} false successes (vision SUCCESS, truth failed), "
                f"{agreement['false_failures']} false failures (vision FAILURE, truth succeeded)."]
    return "\n".join(out)


def to_csv(table: dict[str, Any]) -> str:
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["quantity", "by", "unit", "n", "value"])
    low, high = table["wilson_95"]
    writer.writerow(["trials", "", "", table["trials"], table["trials"]])
    writer.writerow(["successes", "vision", "", table["trials"], table["successes"]])
    writer.writerow(["success_rate", "vision", "", table["trials"], table["success_rate"]])
    writer.writerow(["wilson_95_low", "vision", "", table["trials"], low])
    writer.writerow(["wilson_95_high", "vision", "", table["trials"], high])
    for label, by, unit, n, high_, low_, mean in _metric_lines(table):
        for name, value in (("max", high_), ("min", low_), ("mean", mean)):
            writer.writerow([f"{label} {name}", by, unit, n, value])
    agreement = table["vision_vs_truth"]
    if agreement:
        for name in ("false_successes", "false_failures"):
            writer.writerow([name, "vision vs truth", "", agreement["compared"], agreement[name]])
    return buffer.getvalue().rstrip("\n")


def render(table: dict[str, Any], format: str) -> str:
    if format == "markdown":
        return to_markdown(table)
    if format == "csv":
        return to_csv(table)
    if format == "json":
        return json.dumps(table, indent=2)
    raise ValueError(f"unknown --format '{format}'; choose {', '.join(FORMATS)}")
