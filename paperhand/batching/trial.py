"""One trial of a batch: the function every engine calls, so that a trial gives the same
``result.json`` and the same row whichever engine ran it."""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

RESULT_FILE = "result.json"


@dataclass(frozen=True)
class TrialSpec:
    """What a worker needs to run one seed: plain data, picklable for any engine."""

    task: str
    seed: int
    overrides: Mapping[str, str] = field(default_factory=dict)
    trace: bool = False


def run_trial(spec: TrialSpec, folder: Path) -> dict[str, Any]:
    """Run one seed into ``folder`` (``result.json``, and the trace with ``trace``)."""
    from paperhand.session import run

    def observers(directory: Path) -> list[Any]:
        if not spec.trace:
            return []
        from paperhand.trace.writer import TraceWriter

        return [TraceWriter(directory)]

    return run(spec.task, spec.seed, folder, dict(spec.overrides), observers=observers)


def read_result(folder: Path) -> dict[str, Any] | None:
    """The finished result in a trial folder, or ``None`` when it has none."""
    try:
        return json.loads((folder / RESULT_FILE).read_text())
    except (OSError, ValueError):
        return None
