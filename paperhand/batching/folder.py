"""The batch folder: what was asked (``batch.json``), one folder per finished trial
(``trials/seed-N/``, published whole by a rename), the rows of finished trials in the order
they ended (``trials.jsonl``, last row of a seed wins) and ``summary.json``.

A trial runs in ``trials/seed-N.staging/``; only a trial that finished is renamed to
``trials/seed-N/``, so a folder without one is exactly a seed that a resume reruns.
"""

from __future__ import annotations

import fcntl
import json
import os
import shutil
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from paperhand.batching.trial import read_result

PLAN_FILE = "batch.json"
ROWS_FILE = "trials.jsonl"
SUMMARY_FILE = "summary.json"
TRIALS_DIR = "trials"
STAGING_SUFFIX = ".staging"
LOCK_FILE = "batch.lock"


class FolderBusy(Exception):
    pass


class BatchFolder:
    def __init__(self, directory: Path) -> None:
        self.directory = directory

    @property
    def rows_path(self) -> Path:
        return self.directory / ROWS_FILE

    def exists(self) -> bool:
        return (self.directory / PLAN_FILE).is_file()

    @contextmanager
    def locked(self) -> Iterator[None]:
        """Hold the folder for one batch at a time; the lock goes with the process."""
        self.directory.mkdir(parents=True, exist_ok=True)
        with (self.directory / LOCK_FILE).open("a") as handle:
            try:
                fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                raise FolderBusy(f"another paperhand batch is running in {self.directory}; "
                                 "wait for it or stop it first") from None
            yield

    def trial_dir(self, seed: int) -> Path:
        return self.directory / TRIALS_DIR / f"seed-{seed}"

    def staging_dir(self, seed: int) -> Path:
        return self.directory / TRIALS_DIR / f"seed-{seed}{STAGING_SUFFIX}"

    def read_plan(self) -> dict[str, Any]:
        return json.loads((self.directory / PLAN_FILE).read_text())

    def write_plan(self, plan: dict[str, Any]) -> None:
        _write_atomic(self.directory / PLAN_FILE, json.dumps(plan, indent=2) + "\n")

    def write_summary(self, summary: dict[str, Any]) -> None:
        _write_atomic(self.directory / SUMMARY_FILE, json.dumps(summary, indent=2) + "\n")

    def finished(self, seed: int) -> dict[str, Any] | None:
        return read_result(self.trial_dir(seed))

    def clear_staging(self) -> None:
        for staging in (self.directory / TRIALS_DIR).glob(f"seed-*{STAGING_SUFFIX}"):
            shutil.rmtree(staging, ignore_errors=True)

    def fresh_staging(self, seed: int) -> Path:
        staging = self.staging_dir(seed)
        shutil.rmtree(staging, ignore_errors=True)
        staging.mkdir(parents=True)
        return staging

    def publish(self, seed: int) -> None:
        """Make a finished trial visible in one rename."""
        target = self.trial_dir(seed)
        if target.exists():
            shutil.rmtree(target)
        os.replace(self.staging_dir(seed), target)

    def append_row(self, row: dict[str, Any]) -> None:
        with self.rows_path.open("a") as sink:
            sink.write(json.dumps(row) + "\n")
            sink.flush()
            os.fsync(sink.fileno())

    def rows(self) -> list[dict[str, Any]]:
        """The latest row of each seed, in seed order."""
        return latest_rows(self.directory)


def latest_rows(directory: Path) -> list[dict[str, Any]]:
    latest: dict[int, dict[str, Any]] = {}
    path = directory / ROWS_FILE
    if not path.is_file():
        return []
    for line in path.read_text().splitlines():
        try:
            row = json.loads(line)
        except ValueError:  # a line cut short by a kill
            continue
        if isinstance(row, dict) and isinstance(row.get("seed"), int):
            latest[row["seed"]] = row
    return [latest[seed] for seed in sorted(latest)]


def _write_atomic(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)
