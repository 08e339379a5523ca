"""Where the wall time of a sheet-separation episode goes.

Runs one episode of a shipped separation task on one core and reports the real-time factor
(simulated s per wall s; and per CPU s of this process, which a busy machine's other work
does not lower), the share of wall time in the behaviour tree (ticks, less the
camera and OpenCV work done inside conditions), rendering, OpenCV, physics (with the 1 kHz PD
control) and the ground-truth watchdog, and the frame rate of the vision condition (frames
per second of rendering + counting). For one thread, set ``OPENBLAS_NUM_THREADS=1`` and
``LP_NUM_THREADS=0`` (llvmpipe's rasteriser threads); do not pin it to a busy core.

    python bench/bench_separation.py --task sheet-separation --seed 1 --sim-s 20

``--baseline REV`` first runs the same episode with this benchmark on the package as it was
at git revision REV (extracted with ``git archive`` into a temporary folder, run in a
subprocess), then the current tree, and prints both real-time factors and their ratios: the
baseline measured in the same run, on the same machine state.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import py_trees

import paperhand  # noqa: F401  (sets MUJOCO_GL before MuJoCo loads)
from paperhand.behaviours.context import RunContext
from paperhand.perception import marker_count
from paperhand.robots.interface_only import InterfaceOnly
from paperhand.session import load
from paperhand.tasks.compiler import compile_task
from paperhand.world.catalog import worlds


def _timed_counting() -> dict[str, float]:
    """Wrap the OpenCV counting so that its wall time is summed (benchmark only)."""
    spent = {"opencv": 0.0, "counts": 0}
    original = marker_count.strips_past

    def strips_past(*args, **kwargs):
        began = time.perf_counter()
        try:
            return original(*args, **kwargs)
        finally:
            spent["opencv"] += time.perf_counter() - began
            spent["counts"] += 1

    marker_count.strips_past = strips_past
    return spent


def _timed_watchdog(robot) -> dict[str, float]:
    """Sum the wall time of the world's ground-truth watchdog (benchmark only)."""
    spent = {"watchdog": 0.0}
    original = robot._watchdog

    def watchdog(model, data):
        began = time.perf_counter()
        try:
            return original(model, data)
        finally:
            spent["watchdog"] += time.perf_counter() - began

    robot._watchdog = watchdog
    return spent


def run(task: str, seed: int, sim_s: float, overrides: dict[str, str]) -> dict[str, float]:
    spent = _timed_counting()
    graph = load(task, overrides)
    world = worlds()[graph.world].build(graph.world_params, graph.sheet, seed)
    tree = compile_task(graph)
    context = RunContext(robot=InterfaceOnly(world.robot), sheet=graph.sheet,
                         rng=np.random.default_rng(seed))
    robot = world.robot
    watchdog = _timed_watchdog(robot)
    tree.setup(context=context)
    tick_s = 0.0
    began, began_cpu = time.perf_counter(), time.process_time()
    while robot.time_s < min(sim_s, graph.timeout_s):
        t0 = time.perf_counter()
        tree.tick()
        tick_s += time.perf_counter() - t0
        if tree.root.status != py_trees.common.Status.RUNNING:
            break
        robot.advance()
    wall, cpu = time.perf_counter() - began, time.process_time() - began_cpu
    rendering, physics = robot.wall_s["rendering"], robot.wall_s["physics"]
    opencv = spent["opencv"]
    tree_only = tick_s - rendering - opencv
    metrics = world.metrics()
    world.close()
    vision_s = rendering + opencv
    return {
        "sim_s": round(robot.time_s, 3),
        "wall_s": round(wall, 3),
        "real_time_factor": round(robot.time_s / wall, 3),
        "cpu_s": round(cpu, 3),
        "real_time_factor_cpu": round(robot.time_s / cpu, 3),
        "share_tree": round(tree_only / wall, 3),
        "share_rendering": round(rendering / wall, 3),
        "share_opencv": round(opencv / wall, 3),
        "share_physics": round(physics / wall, 3),
        "share_watchdog": round(watchdog["watchdog"] / wall, 3),
        "share_other": round(1 - (tick_s + physics + watchdog["watchdog"]) / wall, 3),
        "frames": robot.frames_rendered,
        "vision_fps": round(robot.frames_rendered / vision_s, 1) if vision_s else 0.0,
        "render_ms_per_frame": round(1000 * rendering / max(1, robot.frames_rendered), 3),
        "opencv_ms_per_count": round(1000 * opencv / max(1, spent["counts"]), 3),
        "sheets_separated": metrics["sheets_separated"],
        "double_feeds": metrics["double_feeds"],
        "status": str(tree.root.status),
    }


def run_at_revision(revision: str, argv: list[str]) -> dict[str, float]:
    """This benchmark on the package as it was at ``revision``, in a subprocess."""
    root = Path(__file__).resolve().parent.parent
    with tempfile.TemporaryDirectory() as folder:
        archive = subprocess.run(
            ["git", "-C", str(root), "archive", revision, "paperhand"],
            check=True,
            capture_output=True,
        ).stdout
        subprocess.run(["tar", "-x", "-C", folder], input=archive, check=True)
        env = dict(os.environ, PYTHONPATH=folder)
        out = subprocess.run(
            [sys.executable, str(Path(__file__).resolve()), *argv],
            cwd=folder,
            env=env,
            check=True,
            capture_output=True,
            text=True,
        ).stdout
    return json.loads(out.strip().splitlines()[-1])


def _print(report: dict[str, float]) -> None:
    width = max(len(k) for k in report)
    for key, value in report.items():
        print(f"{key:<{width}}  {value}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", default="paperhand/tasks/library/sheet_separation.yaml")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--sim-s", type=float, default=20.0)
    parser.add_argument("--set", action="append", default=[], help="task parameter k=v")
    parser.add_argument("--baseline", help="git revision to measure first, in the same run")
    args = parser.parse_args()
    overrides = dict(item.split("=", 1) for item in args.set)
    baseline = None
    if args.baseline:
        argv = ["--task", args.task, "--seed", str(args.seed), "--sim-s", str(args.sim_s)]
        argv += [f"--set={item}" for item in args.set]
        baseline = run_at_revision(args.baseline, argv)
        print(f"baseline at {args.baseline}:")
        _print(baseline)
        print("this tree:")
    report = run(args.task, args.seed, args.sim_s, overrides)
    _print(report)
    if baseline is not None:
        ratio = report["real_time_factor"] / baseline["real_time_factor"]
        print(
            f"real-time factor {report['real_time_factor']} against {args.baseline}'s "
            f"{baseline['real_time_factor']}: x{ratio:.2f}"
        )
        ratio_cpu = report["real_time_factor_cpu"] / baseline["real_time_factor_cpu"]
        print(
            f"per CPU second {report['real_time_factor_cpu']} against "
            f"{baseline['real_time_factor_cpu']}: x{ratio_cpu:.2f}"
        )
        report = {**report, "baseline": baseline, "ratio": round(ratio, 3)}
        report["ratio_cpu"] = round(ratio_cpu, 3)
    print(json.dumps(report))


if __name__ == "__main__":
    main()
