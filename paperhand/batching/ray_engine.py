"""The Ray engine: each trial is a Ray task on an existing cluster (``ray start --head`` on
one machine, ``ray start --address HEAD:PORT`` on the others), with paperhand installed on
every node. The task runs the same :func:`run_trial` in a temporary folder on its node and
returns the folder's files, which the batch writes into the trial's staging folder."""

from __future__ import annotations

import tempfile
from pathlib import Path
from typing import Any

from paperhand.batching.engine import Ended, Job
from paperhand.batching.trial import TrialSpec, read_result, run_trial

INSTALL_HINT = "pip install 'paperhand[cluster]' (or, in a checkout, pip install '.[cluster]')"


class RayMissing(Exception):
    pass


def ray_trial(spec: TrialSpec) -> dict[str, bytes]:
    """Run on a Ray worker: the trial's files by their path inside the trial folder."""
    with tempfile.TemporaryDirectory(prefix="paperhand-trial-") as scratch:
        folder = Path(scratch) / "trial"
        run_trial(spec, folder)
        return {str(path.relative_to(folder)): path.read_bytes()
                for path in sorted(folder.rglob("*")) if path.is_file()}


def _import_ray() -> Any:
    try:
        import ray
    except ImportError:
        raise RayMissing(f"--engine ray needs Ray, which is not installed: {INSTALL_HINT}") from None
    return ray


class RayEngine:
    name = "ray"

    def __init__(self, address: str | None, cpus_per_trial: float) -> None:
        self._ray = _import_ray()
        self.address = address
        self.cpus_per_trial = cpus_per_trial
        if not self._ray.is_initialized():
            self._ray.init(address=address, log_to_driver=False, include_dashboard=False,
                           configure_logging=False)
        self._remote = self._ray.remote(num_cpus=cpus_per_trial, max_retries=0)(ray_trial)
        self._pending: dict[Any, Job] = {}

    def describe(self) -> dict[str, Any]:
        return {"name": self.name, "address": self.address,
                "cpus_per_trial": self.cpus_per_trial}

    def start(self, job: Job) -> None:
        self._pending[self._remote.remote(job.spec)] = job

    def running(self) -> int:
        return len(self._pending)

    def wait(self, timeout_s: float) -> list[Ended]:
        if not self._pending:
            return []
        ready, _ = self._ray.wait(list(self._pending), num_returns=1, timeout=timeout_s)
        ended = []
        for ref in ready:
            job = self._pending.pop(ref)
            try:
                files = self._ray.get(ref)
            except self._ray.exceptions.RayError as error:
                ended.append(Ended(job, None, f"Ray worker died: {_first_line(error)}"))
                continue
            job.staging.mkdir(parents=True, exist_ok=True)
            for name, data in files.items():
                target = job.staging / name
                target.parent.mkdir(parents=True, exist_ok=True)
                target.write_bytes(data)
            result = read_result(job.staging)
            ended.append(Ended(job, result, "" if result else "Ray task returned no result.json"))
        return ended

    def shutdown(self) -> None:
        for ref in self._pending:
            self._ray.cancel(ref, force=True)
        self._pending.clear()


def _first_line(error: BaseException) -> str:
    text = str(error).strip()
    return f"{type(error).__name__}: {text.splitlines()[0] if text else ''}".rstrip(": ")
