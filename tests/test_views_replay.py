"""The HTML replay page: self-contained, with the run's data inlined."""

from __future__ import annotations

import json
import re

from _trace_double import ScriptedHand, run, sample_tree

from paperhand.trace.writer import TraceWriter
from paperhand.views.replay import write_report


def _page_data(page: str) -> dict:
    match = re.search(r'<script type="application/json" id="run-data">(.*?)</script>', page, re.S)
    assert match
    return json.loads(match.group(1))


def test_report_is_one_file_with_no_external_references(tmp_path):
    run(sample_tree(), ScriptedHand(), [TraceWriter(tmp_path, frame_rate_hz=20)])
    page = write_report(tmp_path).read_text()
    assert not re.search(r"""(src|href)\s*=\s*["'](?!data:|#)""", page)
    assert "http://" not in page.replace("http://www.w3.org/2000/svg", "")
    assert "https://" not in page
    data = _page_data(page)
    assert len(data["times"]) > 30 and data["nodes"][0]["depth"] == 0
    assert all(uri.startswith("data:image/jpeg;base64,") for _, uri in data["frames"]["top"])
    kinds = {(event["node_id"], event["kind"]) for event in data["events"]}
    assert ("0.1.0", "failed") in kinds and ("0.0", "succeeded") in kinds
    assert ("0.2.0", "FAILURE") in kinds and ("0.1.0", "FAILURE") not in kinds
    assert page.count("<svg width=") >= 4


def test_frames_are_downsampled_and_bounded(tmp_path, monkeypatch):
    import paperhand.views.replay as replay

    monkeypatch.setattr(replay, "MAX_FRAMES_PER_CAMERA", 5)
    monkeypatch.setattr(replay, "FRAME_WIDTH", 32)
    robot = ScriptedHand(image_size=(128, 96))
    run(sample_tree(), robot, [TraceWriter(tmp_path, frame_rate_hz=50)])
    data = _page_data(write_report(tmp_path, tmp_path / "out" / "r.html").read_text())
    frames = data["frames"]["top"]
    assert len(frames) == 5 and frames[0][0] == 0


def test_a_killed_run_replays_up_to_its_last_tick(tmp_path):
    run(sample_tree(), ScriptedHand(), [TraceWriter(tmp_path, frame_rate_hz=20)], stop_after=12)
    path = tmp_path / "trace.jsonl"
    path.write_text(path.read_text()[:-7])
    data = _page_data(write_report(tmp_path).read_text())
    assert len(data["times"]) == 11 and data["result"] is None
    assert max(tick for tick, _ in data["frames"]["top"]) <= 10


def test_event_log_leaves_out_failures_that_only_steer_the_tree(tmp_path):
    import py_trees
    from _trace_double import CornerNear, CornerParams, Stroke, StrokeParams

    steer = py_trees.composites.Selector("check or stroke", memory=True, children=[
        CornerNear("near", CornerParams(within_mm=0.1)), Stroke("stroke", StrokeParams())])
    tree = py_trees.trees.BehaviourTree(
        py_trees.composites.Sequence("task", memory=True, children=[steer]))
    run(tree, ScriptedHand(), [TraceWriter(tmp_path, frame_rate_hz=0)])
    data = _page_data(write_report(tmp_path).read_text())
    assert [(e["node_id"], e["kind"]) for e in data["events"]] == [
        ("0.0.1", "started"), ("0.0.1", "succeeded")]
