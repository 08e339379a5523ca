"""PNG figures of a batch folder (matplotlib, Agg backend).

- ``error_distribution.png``: each error metric's histogram, by ground truth and by vision,
  and a strip of its value per seed, coloured by the trial's status
- ``success_vs_params.png``: success against each randomised parameter the world reports
  (card friction, sheet offset, sheet rotation)
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from paperhand.batching.folder import latest_rows
from paperhand.batching.task_metrics import ErrorMetric, error_metrics, measured, number, truth

STATUS_COLOURS = {"SUCCESS": "tab:green", "FAILURE": "tab:red", "ERROR": "tab:gray",
                  "INVALID": "black"}


def _mean(values: Any) -> float | None:
    numbers = [float(v) for v in values if isinstance(v, int | float)] if isinstance(
        values, list) else []
    return float(np.mean(numbers)) if numbers else None


def _norm(values: Any) -> float | None:
    return float(np.linalg.norm(values)) if isinstance(values, list) and values else None


def _plain(value: Any) -> float | None:
    return float(value) if isinstance(value, int | float) and math.isfinite(value) else None


RANDOMISED: dict[str, tuple[str, Callable[[Any], float | None]]] = {
    "frictions": ("mean card friction μ", _mean),
    "sheet_offset_mm": ("sheet offset [mm]", _norm),
    "sheet_yaw_deg": ("sheet rotation [deg]", _plain),
}


def _error_figure(rows: list[dict[str, Any]], metrics: list[ErrorMetric]) -> Figure | None:
    if not metrics:
        return None
    figure = Figure(figsize=(11, 3.2 * len(metrics) + 0.6))
    axes = figure.subplots(len(metrics), 2, squeeze=False)
    for (histogram, strip), metric in zip(axes, metrics, strict=True):
        sources = [("ground truth", truth, metric.truth_key),
                   ("vision", measured, metric.measured_key)]
        for label, values_of, key in sources:
            values = [v for row in rows if (v := number(values_of(row), key)) is not None]
            if not values:
                continue
            histogram.hist(values, bins=min(20, max(5, len(values) // 2)), alpha=0.6, label=label)
            seeds = [row["seed"] for row in rows if number(values_of(row), key) is not None]
            colours = [STATUS_COLOURS.get(row["status"], "black") for row in rows
                       if number(values_of(row), key) is not None]
            marker = "o" if label == "ground truth" else "x"
            strip.scatter(seeds, values, c=colours, marker=marker, label=label)
        unit = f" [{metric.unit}]" if metric.unit else ""
        histogram.set_xlabel(f"{metric.label}{unit}")
        histogram.set_ylabel("trials")
        histogram.legend(fontsize="small")
        strip.set_xlabel("seed")
        strip.set_ylabel(f"{metric.label}{unit}")
        strip.legend(fontsize="small", title="green SUCCESS, red FAILURE, grey ERROR", title_fontsize="small")
    axes[0, 0].set_title("Distribution")
    axes[0, 1].set_title("Per seed")
    return figure


def _params_figure(rows: list[dict[str, Any]]) -> Figure | None:
    present = [key for key in RANDOMISED if any(key in truth(row) for row in rows)]
    if not present:
        return None
    figure = Figure(figsize=(4.2 * len(present), 3.6))
    axes = figure.subplots(1, len(present), squeeze=False)[0]
    for axis, key in zip(axes, present, strict=True):
        label, reduce = RANDOMISED[key]
        points = [(value, row["status"] == "SUCCESS", row["status"]) for row in rows
                  if (value := reduce(truth(row).get(key))) is not None]
        xs = [x for x, _, _ in points]
        ys = [float(ok) for _, ok, _ in points]
        axis.scatter(xs, ys, c=[STATUS_COLOURS.get(s, "black") for *_, s in points])
        axis.set_yticks([0, 1], ["failed", "success"])
        axis.set_ylim(-0.3, 1.3)
        axis.set_xlabel(label)
    return figure


def plot_batch(batch_dir: str | os.PathLike[str],
               out_dir: str | os.PathLike[str] | None = None) -> list[Path]:
    """Draw the batch figures into ``out_dir`` (default ``BATCH_DIR/plots``)."""
    rows = latest_rows(Path(batch_dir))
    if not rows:
        raise ValueError(f"{batch_dir} has no trial rows (trials.jsonl)")
    target = Path(out_dir) if out_dir is not None else Path(batch_dir) / "plots"
    target.mkdir(parents=True, exist_ok=True)
    figures = {"error_distribution": ("error metrics", _error_figure(rows, error_metrics(rows))),
               "success_vs_params": ("success against randomised parameters",
                                     _params_figure(rows))}
    written = []
    for name, (title, figure) in figures.items():
        if figure is None:
            continue
        figure.suptitle(f"{rows[0].get('task', '')}, {len(rows)} trials: {title}",
                        fontsize="small")
        figure.tight_layout()
        path = target / f"{name}.png"
        figure.savefig(path, dpi=110)
        written.append(path)
    return written
