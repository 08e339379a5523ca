"""The batch table from rows: Wilson interval, error metrics by truth and by vision, vision's
disagreements, for results with ``truth``/``measured`` and for the older ``metrics``."""

from __future__ import annotations

import csv
import io
import json

import pytest

from paperhand.batching.table import batch_table, render, wilson_interval


def fold_row(seed: int, status: str, truth_mm: float, vision_mm: float) -> dict:
    return {"task": "valley-fold", "seed": seed, "status": status,
            "truth": {"fold": "C->A", "corner_error_mm": truth_mm},
            "measured": {"distance_CA_mm": vision_mm}}


def separation_row(seed: int, status: str, separated: int, seen: int, doubles: int) -> dict:
    return {"task": "sheet-separation", "seed": seed, "status": status, "params": {"sheets": 7},
            "metrics": {"sheets_separated": separated, "sheets_seen_separated": float(seen),
                        "double_feeds": doubles}}


def test_wilson_interval_matches_the_textbook_values():
    low, high = wilson_interval(10, 10)
    assert high == pytest.approx(1.0) and low == pytest.approx(0.7225, abs=1e-4)
    low, high = wilson_interval(5, 10)
    assert (low, high) == (pytest.approx(0.2366, abs=1e-4), pytest.approx(0.7634, abs=1e-4))
    assert wilson_interval(0, 20)[0] == pytest.approx(0.0)


def test_fold_table_reads_truth_and_measured_and_counts_disagreements():
    rows = [fold_row(1, "SUCCESS", 0.2, 1.5), fold_row(2, "SUCCESS", 6.0, 4.0),
            fold_row(3, "FAILURE", 1.0, 5.5), fold_row(4, "ERROR", 0.0, 0.0)]
    table = batch_table(rows)
    assert table["trials"] == 4 and table["successes"] == 2
    (metric,) = table["metrics"]
    assert metric["label"] == "corner error C–A" and metric["measured_key"] == "distance_CA_mm"
    assert metric["truth"]["max"] == 6.0 and metric["vision"]["min"] == 0.0
    assert table["vision_vs_truth"] == {"compared": 3, "false_successes": 1, "false_failures": 1}


def test_separation_table_from_older_metrics():
    rows = [separation_row(1, "SUCCESS", 7, 7, 0), separation_row(2, "SUCCESS", 6, 7, 1),
            separation_row(3, "FAILURE", 4, 4, 0)]
    table = batch_table(rows)
    labels = [entry["label"] for entry in table["metrics"]]
    assert labels == ["sheets separated", "double feeds"]
    assert table["metrics"][0]["vision"]["mean"] == pytest.approx(6.0)
    assert table["metrics"][1]["vision"] is None
    assert table["vision_vs_truth"] == {"compared": 3, "false_successes": 1, "false_failures": 0}


def test_a_declared_error_metric_wins():
    row = {"task": "t", "seed": 1, "status": "SUCCESS",
           "error_metric": {"label": "gap", "truth": "gap_mm", "measured": "seen_gap_mm",
                            "unit": "mm", "at_most": 1.0},
           "truth": {"gap_mm": 2.0, "fold": "C->A", "corner_error_mm": 0.1},
           "measured": {"seen_gap_mm": 0.5}}
    table = batch_table([row])
    assert [entry["label"] for entry in table["metrics"]] == ["gap"]
    assert table["vision_vs_truth"]["false_successes"] == 1


def test_formats():
    table = batch_table([fold_row(1, "SUCCESS", 0.2, 1.5), fold_row(2, "FAILURE", 3.0, 6.0)])
    markdown = render(table, "markdown")
    assert "| 2 | 1 | 50 % | 9–91 % |" in markdown
    assert "| corner error C–A | vision | mm | 2 | 6 | 1.500 | 3.750 |" in markdown
    lines = list(csv.reader(io.StringIO(render(table, "csv"))))
    assert lines[0] == ["quantity", "by", "unit", "n", "value"]
    assert ["corner error C–A max", "ground truth", "mm", "2", "3"] in lines
    assert json.loads(render(table, "json"))["successes"] == 1
    with pytest.raises(ValueError, match="choose markdown"):
        render(table, "xml")
