"""The HTML replay: one self-contained page (no network) to step through a traced run.

The page (``replay_page.html``) draws the tree coloured by status at the selected tick, the
camera frames (inlined as downsampled base64 JPEG), the event log and the signals. ``#t=12.5``
in the URL opens it at that robot time. Opened with ``#selftest`` it moves its own slider and
writes what changed into the DOM, which is how the browser test checks it.
"""

from __future__ import annotations

import base64
import html
import json
import math
import os
from collections import Counter
from importlib import resources
from pathlib import Path
from typing import Any

import cv2
import numpy as np

from paperhand.trace.reader import FrameRef, Trace
from paperhand.views.run_folder import read_run_trace

MAX_FRAMES_PER_CAMERA = 240
FRAME_WIDTH = 320
FRAME_QUALITY = 70
MAX_EVENTS = 2000
MAX_PLOT_POINTS = 800
PLOT_WIDTH, PLOT_HEIGHT = 460, 110
PLOT_LEFT, PLOT_RIGHT, PLOT_TOP, PLOT_BOTTOM = 46, 8, 16, 18
COLOURS = ("#1565c0", "#ef6c00", "#2e7d32", "#6a1b9a", "#c62828", "#00838f")


def _depths(nodes: list[dict[str, Any]]) -> dict[str, int]:
    return {node["id"]: node["id"].count(".") for node in nodes}


def _frame_uri(ref: FrameRef) -> str | None:
    bgr = cv2.imread(str(ref.path), cv2.IMREAD_COLOR)
    if bgr is None:
        return None
    if bgr.shape[1] > FRAME_WIDTH:
        height = round(bgr.shape[0] * FRAME_WIDTH / bgr.shape[1])
        bgr = cv2.resize(bgr, (FRAME_WIDTH, height), interpolation=cv2.INTER_AREA)
    ok, data = cv2.imencode(".jpg", bgr, [cv2.IMWRITE_JPEG_QUALITY, FRAME_QUALITY])
    return "data:image/jpeg;base64," + base64.b64encode(data.tobytes()).decode() if ok else None


def _frames(trace: Trace) -> dict[str, list[tuple[int, str]]]:
    frames = {}
    for camera, refs in trace.frames.items():
        refs = [ref for ref in refs if ref.tick < trace.ticks]
        if len(refs) > MAX_FRAMES_PER_CAMERA:
            picks = np.linspace(0, len(refs) - 1, MAX_FRAMES_PER_CAMERA).round().astype(int)
            refs = [refs[index] for index in sorted(set(picks))]
        encoded = [(ref.tick, _frame_uri(ref)) for ref in refs]
        frames[camera] = [(tick, uri) for tick, uri in encoded if uri is not None]
    return frames


LOGIC_TYPES = ("All", "Any", "Not")


def _is_control_flow(node: dict[str, Any], nodes: dict[str, dict[str, Any]],
                     children: Counter[str]) -> bool:
    """A failure that steers the tree rather than reporting a problem: a term inside
    ``not/all/any``, a guard's condition, a repeat's ``until`` condition, a condition that a
    fallback moves past."""
    parent = nodes.get(node["parent"] or "")
    if parent is None:
        return False
    index = int(node["id"].rsplit(".", 1)[1])
    last = index == children[parent["id"]] - 1
    return (parent["type"] in LOGIC_TYPES or (parent["type"] == "Guard" and index == 0)
            or (parent["type"] == "RepeatUntil" and index == 1)
            or (parent["type"] == "Selector" and node["kind"] == "condition" and not last))


def _events(trace: Trace) -> list[dict[str, Any]]:
    """Explicit events, plus failures that are not control flow, and primitives' successes."""
    rows = [
        {"tick": e.tick, "t": float(trace.times[e.tick]), "node": e.node, "node_id": e.node_id, "kind": e.kind,
         "message": e.message}
        for e in trace.events if e.tick < trace.ticks
    ]
    told = {(row["node_id"], row["tick"]) for row in rows
            if row["kind"] in ("failed", "succeeded", "stopped")}
    names = {node["id"]: node for node in trace.nodes}
    children = Counter(node["parent"] for node in trace.nodes)
    for node_id, changes in trace.status_changes.items():
        node = names[node_id]
        for tick, status in changes:
            wanted = (status == "FAILURE" and not _is_control_flow(node, names, children)) or (
                status == "SUCCESS" and node["kind"] == "primitive")
            if wanted and (node_id, tick) not in told:
                message = _value_before(trace.feedback_changes.get(node_id, []), tick)
                rows.append({"tick": tick, "t": float(trace.times[tick]), "node": node["name"],
                             "node_id": node_id, "kind": status, "message": message})
    depths = _depths(trace.nodes)
    rows.sort(key=lambda row: (row["tick"], -depths.get(row["node_id"] or "", 0),
                               row["node_id"] or ""))  # in a tick, children before parents
    return rows[:MAX_EVENTS]


def _value_before(changes: list[tuple[int, str]], tick: int) -> str:
    message = ""
    for change_tick, value in changes:
        if change_tick > tick:
            break
        message = value
    return message


def _polyline_points(times: np.ndarray, values: np.ndarray, scale: Any) -> list[str]:
    """SVG polylines, one per stretch of finite values."""
    step = max(1, math.ceil(len(times) / MAX_PLOT_POINTS))
    segments, current = [], []
    for t, v in zip(times[::step], values[::step], strict=True):
        if np.isfinite(v):
            x, y = scale(t, v)
            current.append(f"{x:.1f},{y:.1f}")
        elif current:
            segments.append(" ".join(current))
            current = []
    if current:
        segments.append(" ".join(current))
    return segments


def svg_plot(title: str, times: np.ndarray, series: list[tuple[str, np.ndarray]]) -> str:
    """An inline SVG line plot with a cursor line the page moves to the selected time."""
    finite = [values[np.isfinite(values)] for _, values in series]
    finite = [values for values in finite if values.size]
    if not finite or len(times) < 2:
        return ""
    low = float(min(values.min() for values in finite))
    high = float(max(values.max() for values in finite))
    if high - low < 1e-12:
        low, high = low - 0.5, high + 0.5
    t0, t1 = float(times[0]), float(times[-1])
    x0, x1 = PLOT_LEFT, PLOT_WIDTH - PLOT_RIGHT
    y0, y1 = PLOT_HEIGHT - PLOT_BOTTOM, PLOT_TOP

    def scale(t: float, v: float) -> tuple[float, float]:
        x = x0 + (x1 - x0) * (t - t0) / (t1 - t0) if t1 > t0 else x0
        return x, y0 + (y1 - y0) * (v - low) / (high - low)

    parts = [
        f'<svg width="{PLOT_WIDTH}" height="{PLOT_HEIGHT}" data-t0="{t0}" data-t1="{t1}" '
        f'data-x0="{x0}" data-x1="{x1}" xmlns="http://www.w3.org/2000/svg">',
        f'<text x="{x0}" y="11" font-size="11">{html.escape(title)}</text>',
        f'<rect x="{x0}" y="{y1}" width="{x1 - x0}" height="{y0 - y1}" fill="none" '
        'stroke="#ccc"/>',
        f'<text x="{x0 - 3}" y="{y1 + 8}" font-size="9" text-anchor="end">{high:.4g}</text>',
        f'<text x="{x0 - 3}" y="{y0}" font-size="9" text-anchor="end">{low:.4g}</text>',
        f'<text x="{x0}" y="{PLOT_HEIGHT - 4}" font-size="9">{t0:.2f} s</text>',
        f'<text x="{x1}" y="{PLOT_HEIGHT - 4}" font-size="9" text-anchor="end">{t1:.2f} s</text>',
    ]
    for index, (label, values) in enumerate(series):
        colour = COLOURS[index % len(COLOURS)]
        for points in _polyline_points(times, values, scale):
            parts.append(f'<polyline points="{points}" fill="none" stroke="{colour}" '
                         'stroke-width="1.2"/>')
        if len(series) > 1:
            parts.append(f'<text x="{x1 - 4}" y="{y1 + 10 + 10 * index}" font-size="9" '
                         f'text-anchor="end" fill="{colour}">{html.escape(label)}</text>')
    parts.append(f'<line class="cursor" x1="{x0}" x2="{x0}" y1="{y1}" y2="{y0}"/></svg>')
    return "".join(parts)


def _plots(trace: Trace) -> str:
    plots = [svg_plot(name, trace.times, [(name, trace.signal(name))])
             for name in trace.signal_names]
    if trace.fingertips:
        positions, forces = trace.fingertip_positions, trace.fingertip_forces
        tips = trace.fingertips
        plots.append(svg_plot("fingertip y [mm]", trace.times,
                              [(tip, positions[:, i, 1] * 1000) for i, tip in enumerate(tips)]))
        plots.append(svg_plot("fingertip force z [N]", trace.times,
                              [(tip, forces[:, i, 2]) for i, tip in enumerate(tips)]))
    return "\n".join(plot for plot in plots if plot)


def first_failure(trace: Trace, events: list[dict[str, Any]]) -> int | None:
    """The tick to jump to for "first failure": the first failed node, or for a run that failed
    without one (its timeout stopped the tree) the first node it stopped, else its last tick."""
    failed = [e["tick"] for e in events if e["kind"] in ("failed", "FAILURE")]
    if failed:
        return min(failed)
    if (trace.result or {}).get("status") not in ("FAILURE", "ERROR"):
        return None
    stopped = [e["tick"] for e in events if e["kind"] == "stopped"]
    return min(stopped) if stopped else max(trace.ticks - 1, 0)


def _page_data(trace: Trace) -> dict[str, Any]:
    depths = _depths(trace.nodes)
    events = _events(trace)
    return {
        "task": trace.header.get("task", ""),
        "result": trace.result,
        "times": [round(float(t), 6) for t in trace.times],
        "nodes": [
            {key: node[key] for key in ("id", "parent", "name", "type", "kind", "params")}
            | {"depth": depths[node["id"]]}
            for node in trace.nodes
        ],
        "status": trace.status_changes,
        "feedback": trace.feedback_changes,
        "signals": trace.signal_changes,
        "events": events,
        "first_failure": first_failure(trace, events),
        "frames": _frames(trace),
    }


def _script_safe_json(data: Any) -> str:
    text = json.dumps(data, separators=(",", ":"), allow_nan=False)
    return text.replace("</", "<\\/").replace("<!--", "<\\!--")


def render_report(trace: Trace) -> str:
    """The replay page of a trace, as one HTML string."""
    template = resources.files("paperhand.views").joinpath("replay_page.html").read_text("utf-8")
    title = html.escape(str(trace.header.get("task", "run")))
    return (template.replace("__TITLE__", title)
            .replace("__PLOTS__", _plots(trace))
            .replace("__DATA__", _script_safe_json(_page_data(trace))))


def write_report(run_dir: str | os.PathLike[str],
                 out_html: str | os.PathLike[str] | None = None) -> Path:
    """Write the replay of ``RUN_DIR`` to ``out_html`` (default ``RUN_DIR/report.html``)."""
    trace = read_run_trace(run_dir)
    path = Path(out_html) if out_html is not None else trace.directory / "report.html"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(render_report(trace), encoding="utf-8")
    return path
