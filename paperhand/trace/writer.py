"""The trace writer: a run observer that appends one JSON line per tick and flushes it.

Only changes are written (node statuses, feedback messages, signals, robot state), so a run
that sits still costs a few bytes a tick. Camera frames are JPEG files written before the line
that names them, so a run killed at any moment leaves a trace readable up to its last tick.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import IO, Any

import cv2
import numpy as np
import py_trees

from paperhand.behaviours.context import RunContext
from paperhand.robots.interface import HandArm
from paperhand.trace.format import FORMAT, FRAMES_DIR, TRACE_FILE, VERSION
from paperhand.trace.node_ids import describe_tree, root_of, walk
from paperhand.trace.robot_state import RobotStateReader


def _finite_or_none(value: float) -> float | None:
    return value if math.isfinite(value) else None


def _json_line(record: dict[str, Any]) -> str:
    return json.dumps(record, separators=(",", ":"), default=str, allow_nan=False) + "\n"


def _sanitised(value: Any) -> Any:
    """JSON-safe copy: non-finite floats become ``null`` (JavaScript cannot parse NaN)."""
    if isinstance(value, float):
        return _finite_or_none(value)
    if isinstance(value, dict):
        return {str(k): _sanitised(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_sanitised(v) for v in value]
    if isinstance(value, np.generic):
        return _sanitised(value.item())
    if isinstance(value, np.ndarray):
        return _sanitised(value.tolist())
    return value


class _RateClock:
    """Due once per period of robot time (at t = 0, 1/rate, 2/rate, ...); always if no rate."""

    def __init__(self, rate_hz: float | None) -> None:
        self.rate_hz = rate_hz
        self._next_index = 0

    def due(self, time_s: float) -> bool:
        if self.rate_hz is None:
            return True
        if self.rate_hz <= 0 or time_s * self.rate_hz < self._next_index - 1e-9:
            return False
        self._next_index = math.floor(time_s * self.rate_hz + 1e-9) + 1
        return True


class TraceWriter:
    """Writes ``trace.jsonl`` (and ``frames/``) into ``out_dir`` while the run goes.

    ``cameras=None`` records every camera the robot describes, ``()`` none; frames are taken
    every ``1 / frame_rate_hz`` seconds of robot time, the robot state every
    ``1 / state_rate_hz`` (``None``: every tick). ``started`` chains :meth:`on_event` onto
    ``context.on_event``, so events reach the trace without more wiring.
    """

    def __init__(
        self,
        out_dir: str | os.PathLike[str],
        frame_rate_hz: float = 5.0,
        cameras: tuple[str, ...] | list[str] | None = None,
        jpeg_quality: int = 85,
        state_rate_hz: float | None = 100.0,
    ) -> None:
        self.out_dir = Path(out_dir)
        self.frame_rate_hz = frame_rate_hz
        self.state_rate_hz = state_rate_hz
        self.cameras = None if cameras is None else tuple(cameras)
        self.jpeg_quality = jpeg_quality
        self._file: IO[str] | None = None
        self._tick = 0
        self._last_time_s = 0.0
        self._pending_events: list[tuple[str, str, str]] = []

    @property
    def path(self) -> Path:
        return self.out_dir / TRACE_FILE

    def started(self, tree: py_trees.trees.BehaviourTree, context: RunContext, task: str) -> None:
        robot = context.robot
        self.out_dir.mkdir(parents=True, exist_ok=True)
        root = root_of(tree)
        self._nodes = [(node_id, node) for node_id, _, node in walk(root)]
        self._status: dict[str, str] = {node_id: "INVALID" for node_id, _ in self._nodes}
        self._feedback: dict[str, str] = {node_id: "" for node_id, _ in self._nodes}
        self._signals: dict[str, float | None] = {}
        self._robot_state = RobotStateReader(robot)
        self._last_robot: dict[str, Any] | None = None
        described = robot.describe()
        cameras = described.get("cameras", ()) if self.cameras is None else self.cameras
        self._cameras = tuple(cameras) if self.frame_rate_hz > 0 else ()
        self._frame_clock = _RateClock(self.frame_rate_hz)
        self._state_clock = _RateClock(self.state_rate_hz)
        self._file = self.path.open("w", encoding="utf-8")
        header = {
            "kind": "header",
            "format": FORMAT,
            "version": VERSION,
            "task": task,
            "robot": robot.name,
            "describe": {key: list(names) for key, names in described.items()},
            "decision_period_s": robot.decision_period_s,
            "control_period_s": robot.control_period_s,
            "frame_rate_hz": self.frame_rate_hz,
            "state_rate_hz": self.state_rate_hz,
            "cameras": list(self._cameras),
            "nodes": describe_tree(root),
            **self._robot_state.layout(),
        }
        self._write(_sanitised(header))
        previous_sink = context.on_event

        def sink(node: str, kind: str, message: str) -> None:
            self.on_event(node, kind, message)
            previous_sink(node, kind, message)

        context.on_event = sink

    def on_event(self, node: str, kind: str, message: str) -> None:
        """An event sink ``(node name, kind, message)``; written with the tick it happened in."""
        self._pending_events.append((node, kind, message))

    def ticked(self, tree: py_trees.trees.BehaviourTree, context: RunContext) -> None:
        robot = context.robot
        time_s = robot.time_s
        record: dict[str, Any] = {"kind": "tick", "tick": self._tick, "t": time_s}
        status_changes = self._status_changes()
        if status_changes:
            record["status"] = status_changes
        feedback_changes = self._feedback_changes()
        if feedback_changes:
            record["feedback"] = feedback_changes
        signal_changes = self._signal_changes(context.signals)
        if signal_changes:
            record["signals"] = signal_changes
        if self._state_clock.due(time_s):
            state = self._robot_state.read()
            if state != self._last_robot:
                record["robot"] = state
                self._last_robot = state
        frames = self._capture_frames(robot, time_s)
        if frames:
            record["frames"] = frames
        self._write_events(self._tick, time_s, status_changes)
        self._write(record)
        self._last_time_s = time_s
        self._tick += 1

    def finished(self, result: dict[str, Any]) -> None:
        if self._file is None:
            return
        # Events after the last tick (a tree interrupted at the timeout) go with that tick.
        self._write_events(max(self._tick - 1, 0), self._last_time_s, {})
        self._write({"kind": "end", "ticks": self._tick, "result": _sanitised(result)})
        self._file.close()
        self._file = None

    def _write_events(self, tick: int, time_s: float, status_changes: dict[str, str]) -> None:
        for node, kind, message in self._pending_events:
            self._write({"kind": "event", "tick": tick, "t": time_s, "node": node,
                         "node_id": self._event_node_id(node, status_changes), "event": kind,
                         "message": message})
        self._pending_events.clear()

    def _write(self, record: dict[str, Any]) -> None:
        assert self._file is not None, "TraceWriter.started() was not called"
        self._file.write(_json_line(record))
        self._file.flush()

    def _status_changes(self) -> dict[str, str]:
        changes = {}
        for node_id, node in self._nodes:
            status = node.status.value
            if status != self._status[node_id]:
                changes[node_id] = status
                self._status[node_id] = status
        return changes

    def _feedback_changes(self) -> dict[str, str]:
        changes = {}
        for node_id, node in self._nodes:
            message = str(node.feedback_message or "")
            if message != self._feedback[node_id]:
                changes[node_id] = message
                self._feedback[node_id] = message
        return changes

    def _signal_changes(self, signals: dict[str, float]) -> dict[str, float | None]:
        changes = {}
        for name, value in signals.items():
            safe = _finite_or_none(float(value))
            if name not in self._signals or self._signals[name] != safe:
                changes[name] = safe
                self._signals[name] = safe
        return changes

    def _event_node_id(self, name: str, status_changes: dict[str, str]) -> str | None:
        """The id of the node that sent an event: by name, preferring one that changed now."""
        candidates = [node_id for node_id, node in self._nodes if node.name == name]
        if len(candidates) > 1:
            changed = [node_id for node_id in candidates if node_id in status_changes]
            running = [node_id for node_id in candidates if self._status[node_id] == "RUNNING"]
            candidates = changed or running or candidates
        return candidates[0] if candidates else None

    def _capture_frames(self, robot: HandArm, time_s: float) -> dict[str, str]:
        if not self._cameras or not self._frame_clock.due(time_s):
            return {}
        frames = {}
        for camera in self._cameras:
            relative = Path(FRAMES_DIR) / camera / f"{self._tick:07d}.jpg"
            self._write_jpeg(self.out_dir / relative, robot.camera_frame(camera).rgb)
            frames[camera] = relative.as_posix()
        return frames

    def _write_jpeg(self, path: Path, rgb: np.ndarray) -> None:
        path.parent.mkdir(parents=True, exist_ok=True)
        bgr = cv2.cvtColor(np.ascontiguousarray(rgb), cv2.COLOR_RGB2BGR)
        ok, data = cv2.imencode(".jpg", bgr, [cv2.IMWRITE_JPEG_QUALITY, self.jpeg_quality])
        if not ok:
            raise RuntimeError(f"could not encode a JPEG frame for {path}")
        partial = path.with_suffix(".part")
        partial.write_bytes(data.tobytes())
        os.replace(partial, path)
