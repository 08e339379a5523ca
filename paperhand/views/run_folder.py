"""The trace of a run folder, refused when it belongs to another run than the folder's
``result.json`` (a rerun into the folder without ``--trace`` would otherwise show the old
trace as if it were the new run)."""

from __future__ import annotations

import json
import os
from pathlib import Path

from paperhand.trace.reader import Trace, read_trace

_SAME = ("task", "seed", "status", "reason", "sim_time_s")


def read_run_trace(run_dir: str | os.PathLike[str]) -> Trace:
    """The folder's trace; ValueError if its run's result differs from ``result.json``."""
    trace = read_trace(run_dir)
    path = Path(run_dir) / "result.json"
    if trace.result is None or not path.is_file():
        return trace
    try:
        result = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return trace
    differ = [key for key in _SAME if key in result and key in trace.result
              and result[key] != trace.result[key]]
    if differ:
        key = differ[0]
        raise ValueError(
            f"the trace in {run_dir} belongs to another run than {path} ({key}: "
            f"{trace.result[key]!r} in the trace, {result[key]!r} in result.json); rerun with "
            "--trace into an empty folder (or --force)")
    return trace
