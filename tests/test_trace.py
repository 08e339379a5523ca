"""The trace writer and reader on a scripted robot and a hand-built tree."""

from __future__ import annotations

import json

import numpy as np
import pytest
from _trace_double import ScriptedHand, run, sample_tree
from py_trees.common import Status

from paperhand.trace.reader import TraceFormatError, read_frame, read_trace
from paperhand.trace.writer import TraceWriter


@pytest.fixture(scope="module")
def traced(tmp_path_factory):
    out = tmp_path_factory.mktemp("run")
    robot = ScriptedHand()
    run(sample_tree(), robot, [TraceWriter(out, frame_rate_hz=20.0)])
    return out, robot


def test_trace_reads_back_the_run(traced):
    out, robot = traced
    trace = read_trace(out)
    assert trace.complete and trace.result["status"] == "SUCCESS"
    assert trace.ticks == round(robot.time_s / robot.decision_period_s) + 1
    assert trace.times[0] == 0.0 and trace.times[-1] == pytest.approx(robot.time_s)
    assert [node["id"] for node in trace.nodes][:3] == ["0", "0.0", "0.1"]
    assert trace.nodes[1]["params"] == {"duration_s": 0.2, "label": "stroke"}
    assert trace.status_at(0)["0.0"] == "RUNNING"
    assert trace.status_at(trace.ticks - 1)["0"] == "SUCCESS"
    assert [status for _, status in trace.status_changes["0.1.0"]] == [
        "RUNNING", "FAILURE", "INVALID"]


def test_trace_records_events_with_node_ids(traced):
    trace = read_trace(traced[0])
    failed = [event for event in trace.events if event.kind == "failed"]
    assert len(failed) == 1 and failed[0].node_id == "0.1.0"
    assert failed[0].message == "stroke blocked by the case"
    started = [event.node_id for event in trace.events if event.kind == "started"]
    assert started == ["0.0", "0.1.0", "0.1.1"]
    assert trace.feedback_at(trace.ticks - 1)["0.1.0"] == "stroke blocked by the case"


def test_trace_records_signals_robot_state_and_frames(traced):
    trace = read_trace(traced[0])
    assert {"sheets_in_view", "overlap_detected", "corner_distance_mm"} <= set(trace.signal_names)
    corner = trace.signal("corner_distance_mm")
    assert np.isnan(corner[0]) and corner[-1] <= 5.0
    robot = ScriptedHand()
    positions, forces = trace.fingertip("feed")
    assert positions.shape == (trace.ticks, 3)
    assert positions[0] == pytest.approx(robot.fingertip_pose("feed").position, abs=1e-6)
    assert forces[0] == pytest.approx(robot.fingertip_force("feed"), abs=1e-4)
    assert trace.joint_torques.shape == (trace.ticks, 4)
    frames = trace.frames["top"]
    assert len(frames) == pytest.approx(trace.times[-1] * 20, abs=1.5)
    assert frames[0].time_s == 0.0
    image = read_frame(frames[-1])
    assert image.shape == (48, 64, 3) and image[15].max() > 200


def test_traces_of_two_runs_line_up(tmp_path):
    for name in ("a", "b"):
        run(sample_tree(), ScriptedHand(), [TraceWriter(tmp_path / name, frame_rate_hz=0)])
    a, b = read_trace(tmp_path / "a"), read_trace(tmp_path / "b")
    assert a.nodes == b.nodes and a.status_changes == b.status_changes
    assert a.signal_changes == b.signal_changes


def test_only_changes_are_written(traced):
    lines = (traced[0] / "trace.jsonl").read_text().splitlines()
    ticks = [json.loads(line) for line in lines if '"kind":"tick"' in line]
    status_counts = [len(tick.get("status", {})) for tick in ticks]
    assert status_counts[0] > 1 and sum(1 for count in status_counts if count) < len(ticks) / 2


def test_a_run_killed_half_way_reads_up_to_its_last_tick(tmp_path):
    run(sample_tree(), ScriptedHand(), [TraceWriter(tmp_path, frame_rate_hz=10)], stop_after=20)
    path = tmp_path / "trace.jsonl"
    text = path.read_text()
    path.write_text(text[: len(text) - 25])
    trace = read_trace(tmp_path)
    assert not trace.complete and trace.skipped_lines == 1
    assert trace.ticks == 19 and trace.status_at(18)["0.0"] == "RUNNING"


def test_not_a_trace_is_refused(tmp_path):
    (tmp_path / "trace.jsonl").write_text('{"kind": "something else"}\n')
    with pytest.raises(TraceFormatError):
        read_trace(tmp_path)
    with pytest.raises(TraceFormatError):
        read_trace(tmp_path / "missing")


def test_robot_state_is_read_at_its_own_rate(tmp_path):
    run(sample_tree(), ScriptedHand(), [TraceWriter(tmp_path, frame_rate_hz=0, state_rate_hz=20)])
    lines = [json.loads(line) for line in (tmp_path / "trace.jsonl").read_text().splitlines()]
    ticks = [line["tick"] for line in lines if line["kind"] == "tick" and "robot" in line]
    assert ticks[:3] == [0, 5, 10]
    trace = read_trace(tmp_path)
    positions = trace.fingertip("feed")[0]
    assert (positions[1:5] == positions[0]).all() and (positions[5] != positions[0]).any()


def test_events_after_the_last_tick_go_with_it(tmp_path):
    tree, writer = sample_tree(), TraceWriter(tmp_path, frame_rate_hz=0)
    run(tree, ScriptedHand(), [writer], stop_after=10)
    tree.root.stop(Status.INVALID)
    writer.finished({"status": "FAILURE", "reason": "task timeout_s reached"})
    trace = read_trace(tmp_path)
    assert trace.complete and trace.ticks == 10
    last = trace.events[-1]
    assert (last.kind, last.node_id, last.tick) == ("stopped", "0.0", 9)
    assert last.time_s == pytest.approx(trace.times[-1])


def test_a_time_window_of_a_trace_is_a_trace(traced):
    trace = read_trace(traced[0])
    window = trace.between(0.1, 0.3)
    first = int(np.argmax(trace.times >= 0.1 - 1e-9))
    assert window.times[0] == pytest.approx(0.1) and window.times[-1] == pytest.approx(0.3)
    assert window.ticks == 21
    assert window.status_at(0) == trace.status_at(first)
    assert window.status_at(window.ticks - 1) == trace.status_at(first + window.ticks - 1)
    sliced = trace.signal("sheets_in_view")[first:first + window.ticks]
    assert np.array_equal(window.signal("sheets_in_view"), sliced)
    assert "corner_distance_mm" not in window.signal_names
    assert all(0 <= event.tick < window.ticks for event in window.events)
    assert window.frames["top"][0].tick == 0
    assert np.array_equal(window.fingertip("feed")[0], trace.fingertip("feed")[0][first:][:21])
