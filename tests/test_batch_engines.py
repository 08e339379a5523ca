"""(slow) Both engines run sheet-separation trials into resumable batch folders: a killed
worker is an ERROR row and a retry, Ctrl-C leaves a folder that --resume finishes, and a
local Ray head runs the same trials into the same rows as local processes."""

from __future__ import annotations

import importlib.util
import os
import secrets
import shutil
import signal
import subprocess
import tempfile
import threading
import uuid
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import pytest
from _batch_processes import (
    SEPARATION,
    free_port,
    interrupt,
    kill,
    local_trial_processes,
    ray_trial_processes,
    rows,
    run_batch,
    start_batch,
    wait_for,
    without_wall_clock,
)

pytestmark = pytest.mark.slow
HAS_RAY = importlib.util.find_spec("ray") is not None
needs_ray = pytest.mark.skipif(not HAS_RAY, reason="ray is not installed (pip install '.[cluster]')")


@dataclass(frozen=True)
class RayHead:
    address: str
    env: dict[str, str]
    marker: str


@pytest.fixture(scope="module")
def ray_head(tmp_path_factory: pytest.TempPathFactory) -> Iterator[RayHead]:
    """A Ray head on 127.0.0.1 with two CPUs, for this module only: ``ray start --block`` in
    its own session, so that stopping it stops exactly its processes (not `ray stop`, which
    would stop every Ray cluster of this user), with a temporary folder of its own, so that
    no other `ray.init()` on the machine finds it."""
    if not HAS_RAY:
        pytest.skip("ray is not installed (pip install '.[cluster]')")
    temp_dir = Path(tempfile.mkdtemp(prefix="ph-ray-", dir="/tmp"))  # short: socket paths
    token = temp_dir / "auth_token"
    token.write_text(secrets.token_hex(32) + "\n")
    marker = f"paperhand-test-{uuid.uuid4().hex}"
    env = {**os.environ, "RAY_AUTH_TOKEN_PATH": str(token), "PAPERHAND_TEST_RAY_HEAD": marker,
           "OPENBLAS_NUM_THREADS": "1", "RAY_worker_niceness": "0"}  # Ray's default 15 starves
    # its workers on a busy machine
    port = free_port()
    ports = {option: str(free_port()) for option in (
        "--dashboard-agent-listen-port", "--metrics-export-port",
        "--runtime-env-agent-port", "--dashboard-agent-grpc-port")}
    head = subprocess.Popen(
        ["ray", "start", "--head", "--block", "--num-cpus", "2", "--port", str(port),
         "--node-ip-address", "127.0.0.1", "--include-dashboard=false", "--temp-dir", str(temp_dir),
         "--disable-usage-stats", *(item for pair in ports.items() for item in pair)],
        env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
        start_new_session=True)
    address = f"127.0.0.1:{port}"
    lines: list[str] = []
    reader = threading.Thread(target=lambda: lines.extend(head.stdout or ()), daemon=True)
    reader.start()
    try:
        def up() -> bool:
            if head.poll() is not None:
                raise AssertionError("ray start exited:\n" + "".join(lines))
            return any("Ray runtime started" in line for line in lines)

        wait_for(up, 120, "the Ray head to start")
        yield RayHead(address, env, marker)
    finally:
        head.send_signal(signal.SIGTERM)
        try:
            head.wait(timeout=60)
        except subprocess.TimeoutExpired:
            os.killpg(head.pid, signal.SIGKILL)
            head.wait(timeout=30)
        for pid in ray_trial_processes(marker):
            kill(pid)
        shutil.rmtree(temp_dir, ignore_errors=True)


def _engine_args(engine: str, request: pytest.FixtureRequest) -> tuple[list[str], dict | None]:
    if engine == "local":
        return [], {**os.environ, "OPENBLAS_NUM_THREADS": "1"}
    head: RayHead = request.getfixturevalue("ray_head")
    return ["--engine", "ray", "--address", head.address], head.env


def _workers(engine: str, batch_pid: int, request: pytest.FixtureRequest) -> list[int]:
    if engine == "local":
        return local_trial_processes(batch_pid)
    return ray_trial_processes(request.getfixturevalue("ray_head").marker)


@pytest.mark.parametrize("engine", ["local", pytest.param("ray", marks=needs_ray)])
def test_killed_worker_is_retried_and_an_interrupted_batch_resumes(engine, request, tmp_path):
    out = tmp_path / "batch"
    extra, env = _engine_args(engine, request)
    batch = start_batch(*SEPARATION, "--trials", "3", "--workers", "1", "--retries", "1",
                        "--out", str(out), *extra, env=env)
    try:
        victim = wait_for(lambda: _workers(engine, batch.pid, request), 120, "a trial worker")
        kill(victim[0])
        wait_for(lambda: any(r["status"] == "SUCCESS" for r in rows(out)), 180,
                 "the retried trial to finish")
        output = interrupt(batch)
    finally:
        if batch.poll() is None:
            batch.kill()
            batch.wait(timeout=30)
    assert batch.returncode == 130, output
    assert "--resume" in output
    first = rows(out)
    assert first[0]["seed"] == 1 and first[0]["status"] == "ERROR"
    assert "died" in first[0]["reason"] and first[0]["attempt"] == 1
    assert first[1]["seed"] == 1 and first[1]["status"] == "SUCCESS" and first[1]["attempt"] == 2
    assert (out / "trials" / "seed-1" / "result.json").is_file()
    assert not list((out / "trials").glob("*.staging"))
    unfinished = [seed for seed in (2, 3) if not (out / "trials" / f"seed-{seed}").exists()]
    assert unfinished, "the interrupt came after every trial had finished"

    done = run_batch("--resume", str(out), "--workers", "2", *extra, env=env)
    assert done.returncode == 0, done.stdout + done.stderr
    final = rows(out)
    assert [r["seed"] for r in final if r["status"] == "SUCCESS"].count(1) == 1
    assert {r["seed"] for r in final if r["status"] == "SUCCESS"} == {1, 2, 3}
    assert all((out / "trials" / f"seed-{seed}" / "result.json").is_file() for seed in (1, 2, 3))


@needs_ray
def test_ray_cluster_gives_the_rows_of_local_processes(ray_head, tmp_path):
    local, ray = tmp_path / "local", tmp_path / "ray"
    env = ray_head.env
    done = run_batch(*SEPARATION, "--trials", "2", "--workers", "2", "--trace",
                     "--out", str(local), env=env)
    assert done.returncode == 0, done.stdout + done.stderr
    done = run_batch(*SEPARATION, "--trials", "2", "--workers", "2", "--trace", "--out", str(ray),
                     "--engine", "ray", "--address", ray_head.address, env=env)
    assert done.returncode == 0, done.stdout + done.stderr

    def by_seed(folder: Path) -> dict[int, dict]:
        return {row["seed"]: without_wall_clock(row) for row in rows(folder)}

    assert by_seed(local) == by_seed(ray)
    assert set(by_seed(ray)) == {1, 2}
    for seed in (1, 2):
        local_trace = (local / "trials" / f"seed-{seed}" / "trace.jsonl").read_text()
        ray_trace = (ray / "trials" / f"seed-{seed}" / "trace.jsonl").read_text()
        assert len(ray_trace.splitlines()) == len(local_trace.splitlines()) > 10
        assert list((ray / "trials" / f"seed-{seed}" / "frames").iterdir())
    summary = (ray / "summary.json").read_text()
    assert '"name": "ray"' in summary and ray_head.address in summary
