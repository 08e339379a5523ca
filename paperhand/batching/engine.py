"""What a batch asks of an engine, and the default one: a local process per trial.

An engine starts trials, reports each one as it ends, and says why when a worker died
instead of finishing. A trial writes into its staging folder on the machine that runs the
batch; the batch publishes that folder once the trial has finished.
"""

from __future__ import annotations

import multiprocessing
import multiprocessing.connection
import signal
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

from paperhand.batching.trial import TrialSpec, read_result, run_trial


@dataclass(frozen=True)
class Job:
    spec: TrialSpec
    attempt: int
    staging: Path


@dataclass(frozen=True)
class Ended:
    """A job's end: its result, or ``None`` and why the worker died."""

    job: Job
    result: dict[str, Any] | None
    death: str = ""


class Engine(Protocol):
    name: str

    def describe(self) -> dict[str, Any]: ...

    def start(self, job: Job) -> None: ...

    def running(self) -> int: ...

    def wait(self, timeout_s: float) -> list[Ended]: ...

    def shutdown(self) -> None: ...


def _local_trial(spec: TrialSpec, staging: str) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the batch's to handle
    run_trial(spec, Path(staging))


def death_reason(exitcode: int | None) -> str:
    if exitcode is not None and exitcode < 0:
        try:
            name = signal.Signals(-exitcode).name
        except ValueError:
            name = f"signal {-exitcode}"
        return f"worker process died: killed by {name}"
    return f"worker process died: exit code {exitcode} before writing result.json"


class LocalEngine:
    """One process per trial, forked from a server that has paperhand imported already, so
    that a killed trial takes down only itself and a new trial starts in milliseconds."""

    name = "local"

    def __init__(self) -> None:
        self._context = multiprocessing.get_context("forkserver")
        self._context.set_forkserver_preload(["paperhand.session", "paperhand.batching.trial"])
        self._processes: dict[Any, tuple[Any, Job]] = {}

    def describe(self) -> dict[str, Any]:
        return {"name": self.name}

    def start(self, job: Job) -> None:
        process = self._context.Process(target=_local_trial, args=(job.spec, str(job.staging)),
                                        name=f"paperhand-trial-{job.spec.seed}", daemon=True)
        process.start()
        self._processes[process.sentinel] = (process, job)

    def running(self) -> int:
        return len(self._processes)

    def wait(self, timeout_s: float) -> list[Ended]:
        ready = multiprocessing.connection.wait(list(self._processes), timeout=timeout_s)
        ended = []
        for sentinel in ready:
            process, job = self._processes.pop(sentinel)
            process.join()
            result = read_result(job.staging) if process.exitcode == 0 else None
            ended.append(Ended(job, result, "" if result else death_reason(process.exitcode)))
            process.close()
        return ended

    def shutdown(self) -> None:
        for process, _ in self._processes.values():
            process.kill()
        for process, _ in self._processes.values():
            process.join()
        self._processes.clear()
