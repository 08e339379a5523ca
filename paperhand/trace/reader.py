"""Reads a trace back into arrays: the standard library for the records, numpy for the series.

A trace whose run was killed ends in the middle of a line, or without an ``end`` record; it
reads up to its last complete tick and says so in :attr:`Trace.complete`.
"""

from __future__ import annotations

import bisect
import json
import os
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from paperhand.trace.format import FORMAT, TRACE_FILE, VERSION


class TraceFormatError(ValueError):
    """The folder holds no paperhand trace, or one of a version this reader does not know."""


@dataclass(frozen=True)
class Event:
    tick: int
    time_s: float
    node: str
    node_id: str | None
    kind: str
    message: str


@dataclass(frozen=True)
class FrameRef:
    tick: int
    time_s: float
    path: Path


@dataclass
class Trace:
    """One run's trace. Per-tick arrays have one row per tick, forward-filled from changes."""

    directory: Path
    header: dict[str, Any]
    times: np.ndarray
    status_changes: dict[str, list[tuple[int, str]]]
    feedback_changes: dict[str, list[tuple[int, str]]]
    signal_changes: dict[str, list[tuple[int, float]]]
    events: list[Event]
    frames: dict[str, list[FrameRef]]
    joint_positions: np.ndarray
    joint_torques: np.ndarray
    fingertip_positions: np.ndarray
    fingertip_forces: np.ndarray
    result: dict[str, Any] | None = None
    skipped_lines: int = 0
    _signal_cache: dict[str, np.ndarray] = field(default_factory=dict, repr=False)

    @property
    def complete(self) -> bool:
        """Whether the run reached its end (``finished`` was written)."""
        return self.result is not None

    @property
    def nodes(self) -> list[dict[str, Any]]:
        return self.header["nodes"]

    @property
    def joints(self) -> list[str]:
        return self.header["joints"]

    @property
    def fingertips(self) -> list[str]:
        return self.header["fingertips"]

    @property
    def ticks(self) -> int:
        return len(self.times)

    def status_at(self, tick: int) -> dict[str, str]:
        """Every node's status after the given tick."""
        return {
            node["id"]: _value_at(self.status_changes.get(node["id"], []), tick, "INVALID")
            for node in self.nodes
        }

    def feedback_at(self, tick: int) -> dict[str, str]:
        return {
            node["id"]: _value_at(self.feedback_changes.get(node["id"], []), tick, "")
            for node in self.nodes
        }

    def signal(self, name: str) -> np.ndarray:
        """The signal's value at every tick (NaN before it was first published)."""
        if name not in self._signal_cache:
            values = np.full(self.ticks, np.nan)
            for tick, value in self.signal_changes[name]:
                if tick < self.ticks:
                    values[tick:] = np.nan if value is None else value
            self._signal_cache[name] = values
        return self._signal_cache[name]

    @property
    def signal_names(self) -> list[str]:
        return sorted(self.signal_changes)

    def between(self, start_s: float, end_s: float) -> Trace:
        """The ticks with ``start_s <= t <= end_s``, renumbered from 0, as a trace of its own."""
        first = int(np.searchsorted(self.times, start_s, side="left"))
        stop = int(np.searchsorted(self.times, end_s, side="right"))

        def rebased(changes: dict[str, list[tuple[int, Any]]], default: Any) -> dict:
            """Change lists of the window: the value held at its first tick, then changes."""
            out = {}
            for key, values in changes.items():
                if values and values[0][0] < stop:
                    inside = [(tick - first, v) for tick, v in values if first < tick < stop]
                    out[key] = [(0, _value_at(values, first, default)), *inside]
            return out

        return Trace(
            directory=self.directory,
            header=self.header,
            times=self.times[first:stop],
            status_changes=rebased(self.status_changes, "INVALID"),
            feedback_changes=rebased(self.feedback_changes, ""),
            signal_changes=rebased(self.signal_changes, None),
            events=[replace(e, tick=e.tick - first) for e in self.events
                    if first <= e.tick < stop],
            frames={camera: [replace(f, tick=f.tick - first) for f in refs
                             if first <= f.tick < stop] for camera, refs in self.frames.items()},
            joint_positions=self.joint_positions[first:stop],
            joint_torques=self.joint_torques[first:stop],
            fingertip_positions=self.fingertip_positions[first:stop],
            fingertip_forces=self.fingertip_forces[first:stop],
            result=self.result,
            skipped_lines=self.skipped_lines,
        )

    def fingertip(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """Positions (ticks x 3, m) and forces (ticks x 3, N) of one fingertip."""
        index = self.fingertips.index(name)
        return self.fingertip_positions[:, index], self.fingertip_forces[:, index]


def _value_at(changes: list[tuple[int, Any]], tick: int, default: Any) -> Any:
    index = bisect.bisect_right(changes, tick, key=lambda change: change[0])
    return changes[index - 1][1] if index else default


def _records(path: Path) -> tuple[list[dict[str, Any]], int]:
    """The complete JSON records of a file, and how many broken lines were skipped."""
    records, skipped = [], 0
    with path.open(encoding="utf-8", errors="replace") as lines:
        for line in lines:
            if not line.endswith("\n"):
                skipped += 1
                break
            try:
                records.append(json.loads(line))
            except json.JSONDecodeError:
                skipped += 1
    return records, skipped


def _forward_filled(rows: list[Any], shape: tuple[int, ...]) -> np.ndarray:
    out = np.full((len(rows), *shape), np.nan)
    last = None
    for index, row in enumerate(rows):
        last = row if row is not None else last
        if last is not None:
            out[index] = np.asarray(last, dtype=float).reshape(shape)
    return out


def read_trace(directory: str | os.PathLike[str]) -> Trace:
    """Read ``DIRECTORY/trace.jsonl``; a truncated last line or a missing end are tolerated."""
    directory = Path(directory)
    path = directory / TRACE_FILE if directory.is_dir() else directory
    if not path.is_file():
        raise TraceFormatError(f"no {TRACE_FILE} in {directory}")
    records, skipped = _records(path)
    if not records or records[0].get("kind") != "header" or records[0].get("format") != FORMAT:
        raise TraceFormatError(f"{path} does not start with a {FORMAT} header")
    header = records[0]
    if header.get("version") != VERSION:
        raise TraceFormatError(f"{path} is {FORMAT} version {header.get('version')}, "
                               f"this reader reads version {VERSION}")
    directory = path.parent
    times: list[float] = []
    status: dict[str, list[tuple[int, str]]] = {}
    feedback: dict[str, list[tuple[int, str]]] = {}
    signals: dict[str, list[tuple[int, float]]] = {}
    frames: dict[str, list[FrameRef]] = {}
    robot_rows: list[dict[str, Any] | None] = []
    events: list[Event] = []
    result = None
    for record in records[1:]:
        kind = record.get("kind")
        if kind == "tick":
            tick = len(times)
            times.append(float(record["t"]))
            for node_id, value in record.get("status", {}).items():
                status.setdefault(node_id, []).append((tick, value))
            for node_id, value in record.get("feedback", {}).items():
                feedback.setdefault(node_id, []).append((tick, value))
            for name, value in record.get("signals", {}).items():
                signals.setdefault(name, []).append((tick, value))
            for camera, relative in record.get("frames", {}).items():
                ref = FrameRef(tick, times[-1], directory / relative)
                frames.setdefault(camera, []).append(ref)
            robot_rows.append(record.get("robot"))
        elif kind == "event":
            events.append(Event(int(record["tick"]), float(record.get("t", np.nan)),
                                record["node"], record.get("node_id"), record["event"],
                                record.get("message", "")))
        elif kind == "end":
            result = record.get("result", {})
    joints, tips = len(header["joints"]), len(header["fingertips"])

    def column(key: str, shape: tuple[int, ...]) -> np.ndarray:
        return _forward_filled([row and row[key] for row in robot_rows], shape)

    return Trace(
        directory=directory,
        header=header,
        times=np.asarray(times, dtype=float),
        status_changes=status,
        feedback_changes=feedback,
        signal_changes=signals,
        events=[event for event in events if event.tick < len(times)],
        frames=frames,
        joint_positions=column("q", (joints,)),
        joint_torques=column("tau", (joints,)),
        fingertip_positions=column("tip_p", (tips, 3)),
        fingertip_forces=column("tip_f", (tips, 3)),
        result=result,
        skipped_lines=skipped,
    )


def read_frame(ref: FrameRef) -> np.ndarray:
    """A recorded frame as HxWx3 RGB uint8 (JPEG, decoded with OpenCV)."""
    import cv2

    bgr = cv2.imread(str(ref.path), cv2.IMREAD_COLOR)
    if bgr is None:
        raise FileNotFoundError(ref.path)
    return cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)
