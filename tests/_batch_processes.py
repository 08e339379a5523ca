"""Finding, killing and waiting on the processes of a batch run as a subprocess."""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

SEPARATION = ["sheet-separation", "--set", "sheets=1"]


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return int(probe.getsockname()[1])


def start_batch(*args: str, env: dict[str, str] | None = None) -> subprocess.Popen[str]:
    """A batch that Ctrl-C (SIGINT) interrupts, as in a terminal, even where the tests run in
    the background of a shell without job control, which starts them with SIGINT ignored."""
    return subprocess.Popen([sys.executable, "-m", "paperhand.cli", "batch", *args],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            env=env, preexec_fn=_sigint_as_in_a_terminal)


def _sigint_as_in_a_terminal() -> None:
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def run_batch(*args: str, env: dict[str, str] | None = None,
              timeout_s: float = 300) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "paperhand.cli", "batch", *args],
                          capture_output=True, text=True, env=env, timeout=timeout_s)


def _cmdline(pid: int) -> str:
    try:
        return Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ").decode()
    except OSError:
        return ""


def _parents() -> dict[int, int]:
    parents = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                stat = (entry / "stat").read_text()
            except OSError:
                continue
            parents[int(entry.name)] = int(stat.rsplit(")", 1)[1].split()[1])
    return parents


def local_trial_processes(batch_pid: int) -> list[int]:
    """Trial processes of a local batch: forked by its forkserver, so they share its cmdline."""
    parents = _parents()
    servers = [pid for pid, parent in parents.items()
               if parent == batch_pid and "forkserver" in _cmdline(pid)]
    return [pid for pid, parent in parents.items() if parent in servers]


def ray_trial_processes(marker: str) -> list[int]:
    """Ray workers running a trial for the head whose environment carries ``marker``."""
    found = []
    for pid in _parents():
        if _cmdline(pid).startswith("ray::ray_trial"):
            try:
                environ = Path(f"/proc/{pid}/environ").read_bytes()
            except OSError:
                continue
            if marker.encode() in environ:
                found.append(pid)
    return found


def wait_for(check: Callable[[], object], timeout_s: float, what: str) -> object:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        value = check()
        if value:
            return value
        time.sleep(0.2)
    raise AssertionError(f"timed out after {timeout_s} s waiting for {what}")


def rows(directory: Path) -> list[dict]:
    path = directory / "trials.jsonl"
    return [json.loads(line) for line in path.read_text().splitlines()] if path.exists() else []


def interrupt(process: subprocess.Popen[str], timeout_s: float = 60) -> str:
    process.send_signal(signal.SIGINT)
    output, _ = process.communicate(timeout=timeout_s)
    return output


def kill(pid: int) -> None:
    os.kill(pid, signal.SIGKILL)


WALL_CLOCK = ("wall_time_s",)


def without_wall_clock(row: dict) -> dict:
    """A row less what depends on the machine's speed (wall-clock times)."""
    kept = {k: v for k, v in row.items() if k not in WALL_CLOCK}
    for section in ("truth", "measured", "metrics"):
        if isinstance(row.get(section), dict):
            kept[section] = {k: v for k, v in row[section].items() if not k.startswith("wall_")}
    return kept
