"""PNG figures of a run, drawn like the seeds' own (matplotlib, Agg backend).

- ``fingertip_y.png``: overlap detection and fingertip y over time, hand frame
- ``fingertip_xy.png``: each fingertip's path in the x–y plane, hand frame
- ``senoo_fig10_11.png`` (runs of the Senoo hand): overlap signal and both fingertips' y in
  the stack's frame (x along the cards from the top card's rest leading edge, y along the face
  normal from the front face), as Senoo et al. 2024 Figs. 10–11
- ``senoo_fig12.png`` (runs of the Senoo hand): the feed fingertip's path in that x–y plane,
  with the stack's face, as Senoo et al. 2024 Fig. 12
- ``fingertip_force_z.png``: force and position along z of each fingertip, with the impedance
  controller's set-points when published (Namiki & Yokosawa Fig. 10)
- ``corner_distance.png``: corner distances and errors over time (folds)
- ``signals.png``: every published signal

A figure is drawn only when the trace holds its data. Signal names: docs/trace-format.md.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from paperhand.trace.reader import Trace
from paperhand.views.run_folder import read_run_trace

COUNT_SIGNALS = ("sheets_past", "sheets_in_view")
CORNER_PREFIXES = ("corner_", "distance_", "adjust_", "cover_", "fold_edge_")
MAX_SIGNAL_PANELS = 12


def _subplots(rows: int, cols: int, figsize: tuple[float, float], **options: Any) -> Any:
    """A figure of its own (no pyplot state) and its axes as a 2-D array."""
    figure = Figure(figsize=figsize)
    return figure, figure.subplots(rows, cols, squeeze=False, **options)


def _signals(trace: Trace, prefixes: tuple[str, ...]) -> list[str]:
    return [name for name in trace.signal_names if name.startswith(prefixes)]


def _overlap(trace: Trace) -> list[tuple[str, np.ndarray]]:
    """Sheet counts and the overlap signal: 1 when two or more sheets are seen (Fig. 10)."""
    counts = [name for name in COUNT_SIGNALS if name in trace.signal_changes]
    series = [(name, trace.signal(name)) for name in counts]
    if "overlap_detected" in trace.signal_changes:
        series.append(("overlap_detected", trace.signal("overlap_detected")))
    elif counts:
        count = trace.signal(counts[0])
        overlap = np.where(np.isnan(count), np.nan, (count >= 2).astype(float))
        series.append((f"overlap ({counts[0]} ≥ 2)", overlap))
    return series


def _fingertip_y(trace: Trace) -> Figure | None:
    if not trace.fingertips:
        return None
    overlap = _overlap(trace)
    rows = 2 if overlap else 1
    figure, axes = _subplots(rows, 1, (8, 2.6 * rows + 0.6), sharex=True,
                             height_ratios=[1, 2][-rows:])
    if overlap:
        axis = axes[0, 0]
        for name, values in overlap:
            axis.step(trace.times, values, where="post", label=name)
        axis.set_ylabel("sheets / overlap")
        axis.legend(loc="upper right", fontsize="small")
        axis.set_title("Overlap detection")
    axis = axes[-1, 0]
    for name in trace.fingertips:
        axis.plot(trace.times, trace.fingertip(name)[0][:, 1] * 1000, label=name)
    axis.set_xlabel("time [s]")
    axis.set_ylabel("fingertip y [mm]")
    axis.set_title("Fingertip y over time (hand frame)")
    axis.legend(loc="upper right", fontsize="small")
    return figure


def _fingertip_xy(trace: Trace) -> Figure | None:
    tips = trace.fingertips
    if not tips:
        return None
    figure, axes = _subplots(1, len(tips), (4 * len(tips), 4))
    for axis, name in zip(axes[0], tips, strict=True):
        path = trace.fingertip(name)[0] * 1000
        axis.plot(path[:, 0], path[:, 1], linewidth=0.8)
        axis.plot(path[:1, 0], path[:1, 1], "o", label="start")
        axis.set_aspect("equal", adjustable="datalim")
        axis.set_xlabel("x [mm]")
        axis.set_ylabel("y [mm]")
        axis.set_title(f"{name}: x–y path (hand frame)")
        axis.legend(fontsize="small")
    return figure


SENOO = "Senoo et al. 2024"


def _stack_frame(trace: Trace, name: str) -> np.ndarray | None:
    """A fingertip's (x, y) in mm in the card stack's frame, for runs of the Senoo hand."""
    if trace.header.get("robot") != "senoo-hand" or name not in trace.fingertips:
        return None
    from paperhand.world.card_stack import stack_frame_mm

    return stack_frame_mm(trace.fingertip(name)[0])


def _senoo_overlap_y(trace: Trace) -> Figure | None:
    tips = {name: _stack_frame(trace, name) for name in ("feed", "return")}
    if any(path is None for path in tips.values()):
        return None
    overlap = _overlap(trace)
    figure, axes = _subplots(2, 1, (8, 5.8), sharex=True, height_ratios=[1, 2])
    axis = axes[0, 0]
    for name, values in overlap:
        axis.step(trace.times, values, where="post", label=name)
    axis.set_ylabel("overlap (1: two or more)")
    axis.set_title(f"Detection of multiple sheets ({SENOO}, Fig. 10)")
    if overlap:
        axis.legend(loc="upper right", fontsize="small")
    axis = axes[1, 0]
    for name, path in tips.items():
        axis.plot(trace.times, path[:, 1], label=f"{name} finger")
    axis.axhline(0.0, color="0.5", linewidth=0.6)
    axis.set_xlabel("time [s]")
    axis.set_ylabel("fingertip y [mm] (0: stack face)")
    axis.set_title(f"Time response of the fingertip motion ({SENOO}, Fig. 11)")
    axis.legend(loc="upper right", fontsize="small")
    return figure


def _senoo_xy(trace: Trace) -> Figure | None:
    path = _stack_frame(trace, "feed")
    if path is None:
        return None
    figure, axes = _subplots(1, 1, (7, 5))
    axis = axes[0, 0]
    axis.plot(path[:, 0], path[:, 1], linewidth=0.8, label="feed fingertip")
    axis.plot(path[:1, 0], path[:1, 1], "o", label="start")
    axis.axhline(0.0, color="0.5", linewidth=0.6, label="stack face")
    axis.set_aspect("equal", adjustable="datalim")
    axis.set_xlabel("x [mm] along the cards (0: rest leading edge)")
    axis.set_ylabel("y [mm] (0: stack face)")
    axis.set_title(f"Feed fingertip path in the x–y plane ({SENOO}, Fig. 12)")
    axis.legend(fontsize="small")
    return figure


def _force_z(trace: Trace) -> Figure | None:
    tips = trace.fingertips
    if not tips:
        return None
    figure, axes = _subplots(len(tips), 2, (10, 2.4 * len(tips) + 0.6), sharex=True)
    for row, name in enumerate(tips):
        positions, forces = trace.fingertip(name)
        force_axis, position_axis = axes[row]
        force_axis.plot(trace.times, forces[:, 2], label="measured")
        position_axis.plot(trace.times, positions[:, 2] * 1000, label="measured")
        for signal in _signals(trace, ("impedance_",)):
            if not signal.endswith(f".{name}"):
                continue
            target = force_axis if "force" in signal else position_axis
            target.plot(trace.times, trace.signal(signal), "--", label=signal.split(".")[0])
        force_axis.set_ylabel(f"{name}\nforce z [N]")
        position_axis.set_ylabel("position z [mm]")
        force_axis.legend(fontsize="small")
        position_axis.legend(fontsize="small")
    axes[0, 0].set_title("Fingertip force along z" + _cite(trace, "dual-arm", "Fig. 10 a–b"))
    axes[0, 1].set_title("Fingertip position along z" + _cite(trace, "dual-arm", "Fig. 10 c–d"))
    axes[-1, 0].set_xlabel("time [s]")
    axes[-1, 1].set_xlabel("time [s]")
    return figure


PAPERS = {"senoo-hand": "Senoo et al. 2024", "dual-arm": "Namiki & Yokosawa 2021"}
"""The paper whose figures a robot's runs reproduce."""


def _cite(trace: Trace, robot: str, figure: str) -> str:
    """`` (Senoo et al. 2024, Fig. 11)`` for a run of the robot that paper used, else ""."""
    if trace.header.get("robot") != robot:
        return ""
    return f" ({PAPERS[robot]}, {figure})"


def _panels(trace: Trace, names: list[str], title: str) -> Figure | None:
    names = names[:MAX_SIGNAL_PANELS]
    if not names:
        return None
    figure, axes = _subplots(len(names), 1, (8, 1.8 * len(names) + 0.8), sharex=True)
    for axis, name in zip(axes[:, 0], names, strict=True):
        axis.step(trace.times, trace.signal(name), where="post")
        axis.set_ylabel(name, fontsize="small")
    axes[0, 0].set_title(title)
    axes[-1, 0].set_xlabel("time [s]")
    return figure


FIGURES: dict[str, Callable[[Trace], Figure | None]] = {
    "fingertip_y": _fingertip_y,
    "fingertip_xy": _fingertip_xy,
    "senoo_fig10_11": _senoo_overlap_y,
    "senoo_fig12": _senoo_xy,
    "fingertip_force_z": _force_z,
    "corner_distance": lambda trace: _panels(
        trace, _signals(trace, CORNER_PREFIXES), "Corner distance over time"),
    "signals": lambda trace: _panels(trace, trace.signal_names, "Signals"),
}


def plot_run(run_dir: str | os.PathLike[str],
             out_dir: str | os.PathLike[str] | None = None,
             window_s: tuple[float, float] | None = None) -> list[Path]:
    """Draw the figures of a traced run into ``out_dir`` (default ``RUN_DIR/plots``).

    ``window_s=(9, 13)`` draws only that stretch of robot time (Senoo et al. 2024 Fig. 11
    shows 9–13 s).
    """
    trace = read_run_trace(run_dir)
    target = Path(out_dir) if out_dir is not None else trace.directory / "plots"
    if window_s is not None:
        trace = trace.between(*window_s)
    target.mkdir(parents=True, exist_ok=True)
    written = []
    if trace.ticks < 2:
        return written
    suffix = "" if trace.complete else " (run did not finish)"
    for name, draw in FIGURES.items():
        figure = draw(trace)
        if figure is None:
            continue
        figure.suptitle(f"{trace.header.get('task', '')}{suffix}", fontsize="small")
        figure.tight_layout()
        path = target / f"{name}.png"
        figure.savefig(path, dpi=110)
        written.append(path)
    return written
