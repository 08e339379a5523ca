"""``paperhand run``: one run with its observers, a summary table, and the exit code."""

from __future__ import annotations

import shutil
from pathlib import Path
from typing import Any

from rich.console import Console
from rich.table import Table

from paperhand.tasks.diagnostics import TaskFileError
from paperhand.tasks.observer import RunObserver

EXIT = {"SUCCESS": 0, "FAILURE": 1, "INVALID": 2, "ERROR": 3}


def _observers(
    out_dir: Path, timeout_s: float, console: Console, *, trace: bool, live: bool,
    video: Path | None, video_camera: str | None, video_fps: float,
) -> list[RunObserver]:
    watchers: list[RunObserver] = []
    if trace:
        from paperhand.trace.writer import TraceWriter

        watchers.append(TraceWriter(out_dir))
    if video is not None:
        from paperhand.views.video import VideoWriter

        watchers.append(VideoWriter(video, camera=video_camera, fps=video_fps))
    if live:
        from paperhand.views.live import LiveView

        watchers.append(LiveView(console))
    elif console.is_terminal:
        from paperhand.progress import ProgressObserver

        watchers.append(ProgressObserver(timeout_s, console))
    return watchers


def _shown(value: Any) -> str:
    if isinstance(value, float):
        return str(int(value)) if value.is_integer() else f"{value:.3f}"
    if isinstance(value, list) and len(value) > 8:
        return f"[{len(value)} values]"
    return str(value)


def summary_table(result: dict[str, Any]) -> Table:
    table = Table(title=f"{result['task']} — seed {result['seed']}", show_header=False)
    table.add_column("what")
    table.add_column("value", overflow="fold")
    table.add_row("status", str(result["status"]))
    table.add_row("reason", str(result["reason"]))
    sim, wall = result.get("sim_time_s", 0.0), result.get("wall_time_s", 0.0)
    table.add_row("time", f"{sim:.2f} s simulated in {wall:.2f} s "
                  f"(×{sim / wall if wall else 0:.2f} real time)")
    for section in ("truth", "measured"):
        for key, value in sorted(result.get(section, {}).items()):
            table.add_row(f"{section}.{key}", _shown(value))
    return table


def prepare_out_dir(out_dir: Path | None, force: bool) -> str:
    """Why ``out_dir`` cannot take a new run (it holds files of another one), or "".

    With ``force`` its contents are removed first, so no old trace or video outlives the run
    it belongs to.
    """
    if out_dir is None or not out_dir.exists():
        return ""
    if not out_dir.is_dir():
        return f"--out {out_dir} is a file, not a folder"
    entries = sorted(out_dir.iterdir())
    if not entries:
        return ""
    if not force:
        shown = ", ".join(e.name for e in entries[:4]) + (", ..." if len(entries) > 4 else "")
        return (f"--out {out_dir} is not empty ({shown}); choose a new folder, or add --force "
                "to clear it")
    for entry in entries:
        if entry.is_dir() and not entry.is_symlink():
            shutil.rmtree(entry)
        else:
            entry.unlink()
    return ""


def run_command(
    task: str, seed: int, out_dir: Path | None, overrides: dict[str, str], *, trace: bool,
    live: bool, video: Path | None, video_camera: str | None, video_fps: float,
    timeout_s: float | None = None,
) -> int:
    from paperhand.session import TaskNotFound, base_result, load, run, write_result

    err = Console(stderr=True, highlight=False)
    out = Console(highlight=False)
    try:
        graph = load(task, overrides)
    except TaskNotFound as error:
        err.print(f"paperhand: {error}", markup=False)
        return 2
    except TaskFileError as error:
        err.print(str(error), markup=False)
        if out_dir is not None:
            write_result(out_dir, base_result(task, seed, "INVALID", str(error)))
        return 2
    directory = out_dir or Path("runs") / f"{graph.name}-seed{seed}"
    if (trace or video) and out_dir is None:
        err.print(f"writing to {directory}", markup=False)

    def factory(folder: Path) -> list[RunObserver]:
        bound = graph.timeout_s if timeout_s is None else timeout_s
        return _observers(folder, bound, err, trace=trace, live=live, video=video,
                          video_camera=video_camera, video_fps=video_fps)

    result = run(task, seed, directory, overrides, observers=factory, timeout_s=timeout_s)
    out.print(summary_table(result))
    err.print(f"result: {directory / 'result.json'}", markup=False)
    return EXIT.get(result["status"], 3)
