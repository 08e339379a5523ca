"""Where a trial's numbers are and which of them is the task's error metric.

A result holds the simulator's ground truth (``truth``; evaluation only) and what the robot's
own sensing measured (``measured``); results written before that split hold both in
``metrics``. Vision decides a run's ``status``.

The error metric is read from the result when it declares one (``error_metric``: ``label``,
``truth``, ``measured``, and ``at_most``, the largest truth value that counts as success);
otherwise it is recognised from what the world reports: a fold world names its fold
(``fold: C->A``) next to ``corner_error_mm``, and the ``coincide`` check on those points
publishes ``distance_CA_mm``; a card stack reports ``sheets_separated`` and ``double_feeds``
next to the cards asked for (the task's ``sheets`` parameter).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

FOLD_LIMIT_MM = 5.0


def truth(row: dict[str, Any]) -> dict[str, Any]:
    return row.get("truth") or row.get("metrics") or {}


def measured(row: dict[str, Any]) -> dict[str, Any]:
    return row.get("measured") or row.get("metrics") or {}


def number(values: dict[str, Any], key: str | None) -> float | None:
    value = values.get(key) if key else None
    if isinstance(value, bool):
        return float(value)
    if isinstance(value, int | float) and math.isfinite(value):
        return float(value)
    return None


@dataclass(frozen=True)
class ErrorMetric:
    label: str
    truth_key: str
    measured_key: str | None
    unit: str

    def truth_success(self, row: dict[str, Any]) -> bool | None:
        """Whether ground truth says the trial succeeded; ``None`` when it cannot say."""
        values = truth(row)
        if isinstance(values.get("success"), bool):
            return values["success"]
        declared = row.get("error_metric")
        value = number(values, self.truth_key)
        if value is None:
            return None
        if isinstance(declared, dict) and isinstance(declared.get("at_most"), int | float):
            return value <= declared["at_most"]
        if self.truth_key == "corner_error_mm":
            return value <= FOLD_LIMIT_MM
        if self.truth_key == "sheets_separated":
            wanted = number(row.get("params") or {}, "sheets")
            feeds = number(values, "double_feeds") or 0.0
            return wanted is not None and value >= wanted and feeds == 0
        return None


def error_metrics(rows: list[dict[str, Any]]) -> list[ErrorMetric]:
    """The error metrics of the rows' task, from the first row that reports any."""
    for row in rows:
        declared = row.get("error_metric")
        if isinstance(declared, dict) and isinstance(declared.get("truth"), str):
            return [ErrorMetric(str(declared.get("label", declared["truth"])), declared["truth"],
                                declared.get("measured"), str(declared.get("unit", "")))]
        values = truth(row)
        fold = values.get("fold")
        if isinstance(fold, str) and "corner_error_mm" in values:
            bring, _, onto = fold.partition("->")
            return [ErrorMetric(f"corner error {bring}–{onto}", "corner_error_mm",
                                f"distance_{bring}{onto}_mm", "mm")]
        if "sheets_separated" in values:
            return [ErrorMetric("sheets separated", "sheets_separated", "sheets_seen_separated",
                                "sheets"),
                    ErrorMetric("double feeds", "double_feeds", None, "feeds")]
    return []
