"""Real-time factor of the valley-fold episode against a baseline world, measured in one run.

    python bench/bench_fold.py [--task valley-fold] [--seed 1] [--sim-s 20] [--full]
                               [--baseline e288496 | --no-baseline]

Each measurement runs the task in its own process on one thread: the first ``--sim-s``
simulated seconds (the task's ``timeout_s`` set to that), once with the code of the baseline
commit (checked out into a temporary git worktree) and once with this tree; ``--full`` also
runs the whole episode with this tree and reports its wall time and outcome. The baseline
defaults to the world before the lattice mesh, stiff layers and contact-only pinch. Wall time
is split (this tree only) into physics, rendering, marker vision, IK and the rest by wrapping
those calls with timers; behaviours never read the wall clock.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BASELINE = "e288496"

CHILD = r"""
import json, sys, time
from collections import defaultdict
import paperhand  # sets MUJOCO_GL
from paperhand.session import run
task, seed, overrides, split = json.loads(sys.argv[1])
spent = defaultdict(float)
def timed(label, function):
    def wrapper(*args, **kwargs):
        start = time.perf_counter()
        try:
            return function(*args, **kwargs)
        finally:
            spent[label] += time.perf_counter() - start
    return wrapper
if split:
    import mujoco
    import paperhand.perception.corners as corners
    from paperhand.robots.interface import HandArm
    robot_module = None
    for name in ("paperhand.robots.origami_robot", "paperhand.world.origami_robot"):
        try:
            robot_module = __import__(name, fromlist=["DualArmRobot"])
            break
        except ImportError:
            pass
    step = mujoco.mj_step
    class Physics:
        def __getattr__(self, name):
            return timed("physics", step) if name == "mj_step" else getattr(mujoco, name)
    robot_module.mujoco = Physics()
    robot = robot_module.DualArmRobot
    robot.camera_frame = timed("render", robot.camera_frame)
    robot._solve_hand = timed("ik", robot._solve_hand)
    corners.find_markers = timed("vision", corners.find_markers)
start = time.perf_counter()
result = run(task, seed=seed, overrides=overrides)
wall = time.perf_counter() - start
truth = result.get("truth", result.get("metrics", {}))
print("BENCH " + json.dumps({
    "status": result["status"], "reason": result["reason"],
    "sim_s": result.get("sim_time_s", 0.0), "wall_s": wall, "spent": dict(spent),
    "corner_error_3d_mm": truth.get("corner_error_3d_mm"),
    "durations": result.get("primitive_durations_s", {}),
}))
"""


def measure(tree: Path, task: str, seed: int, overrides: dict[str, str], split: bool) -> dict:
    env = {**os.environ, "PYTHONPATH": str(tree), "OPENBLAS_NUM_THREADS": "1",
           "LP_NUM_THREADS": "0"}
    out = subprocess.run(
        [sys.executable, "-c", CHILD, json.dumps([task, seed, overrides, split])],
        cwd=tree, env=env, capture_output=True, text=True, check=False,
    )
    for line in out.stdout.splitlines():
        if line.startswith("BENCH "):
            return json.loads(line[6:])
    raise RuntimeError(f"the run in {tree} printed no result:\n{out.stderr[-2000:]}")


def _row(label: str, m: dict) -> str:
    rtf = m["sim_s"] / m["wall_s"]
    error = m.get("corner_error_3d_mm")
    error_text = f"{error:.2f} mm" if isinstance(error, float) else "-"
    return (f"| {label} | {m['sim_s']:.1f} | {m['wall_s']:.1f} | {rtf:.3f} | {m['status']} | "
            f"{error_text} |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", default="valley-fold")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--sim-s", type=float, default=20.0,
                        help="simulated seconds of the bounded comparison")
    parser.add_argument("--full", action="store_true", help="also run the whole episode")
    parser.add_argument("--baseline", default=BASELINE, help="commit of the baseline world")
    parser.add_argument("--no-baseline", action="store_true")
    args = parser.parse_args()
    bounded = {"timeout_s": f"{args.sim_s:g}"}
    rows = []
    if not args.no_baseline:
        with tempfile.TemporaryDirectory() as scratch:
            tree = Path(scratch) / "baseline"
            subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", "-q",
                            str(tree), args.baseline], check=True)
            try:
                base = measure(tree, args.task, args.seed, bounded, split=False)
            finally:
                subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force",
                                str(tree)], check=False)
        rows.append((f"baseline {args.baseline}, first {args.sim_s:g} s", base))
    now = measure(ROOT, args.task, args.seed, bounded, split=True)
    rows.append((f"this tree, first {args.sim_s:g} s", now))
    if args.full:
        rows.append(("this tree, whole episode",
                     measure(ROOT, args.task, args.seed, {}, split=True)))
    print(f"{args.task} seed {args.seed}, one thread\n")
    print("| run | simulated s | wall s | real-time factor | status | C-A 3D (truth) |")
    print("|---|---|---|---|---|---|")
    for label, m in rows:
        print(_row(label, m))
    if not args.no_baseline:
        ratio = (now["sim_s"] / now["wall_s"]) / (base["sim_s"] / base["wall_s"])
        print(f"\nspeed-up over the baseline on the same simulated span: {ratio:.2f}x")
    for label, m in rows[1:]:
        wall = m["wall_s"]
        shares = ", ".join(f"{k} {100 * v / wall:.0f} %" for k, v in
                           sorted(m["spent"].items(), key=lambda kv: -kv[1]))
        print(f"{label}: {shares}, rest {100 * (wall - sum(m['spent'].values())) / wall:.0f} %")
        if m["durations"]:
            print("  robot time per primitive: " + ", ".join(
                f"{k} {v:.1f} s" for k, v in m["durations"].items()))


if __name__ == "__main__":
    main()
