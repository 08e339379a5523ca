"""Real-time factor of the valley-fold episode and where its wall time goes.

    python bench/bench_fold.py [--task valley-fold] [--seed 1] [--set timeout_s=40]

Wraps the expensive calls with wall-clock timers (benchmark only; behaviours never read the
wall clock): physics steps, camera rendering, marker vision, IK, the rest (tree, Python).
"""

from __future__ import annotations

import argparse
import time
from collections import defaultdict
from collections.abc import Callable
from typing import Any

import paperhand.perception.corners as corners
from paperhand.robots import origami_robot
from paperhand.session import run

SPENT: dict[str, float] = defaultdict(float)


def _timed(label: str, function: Callable[..., Any]) -> Callable[..., Any]:
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        start = time.perf_counter()
        try:
            return function(*args, **kwargs)
        finally:
            SPENT[label] += time.perf_counter() - start

    return wrapper


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--task", default="valley-fold")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                        help="a task parameter, e.g. timeout_s=40 to bound the episode")
    args = parser.parse_args()
    origami_robot.mujoco = _Physics()
    robot = origami_robot.DualArmRobot
    robot.camera_frame = _timed("render", robot.camera_frame)
    robot._solve_hand = _timed("ik", robot._solve_hand)
    corners.find_markers = _timed("vision", corners.find_markers)
    start = time.perf_counter()
    result = run(args.task, seed=args.seed,
                 overrides=dict(item.split("=", 1) for item in args.set))
    wall = time.perf_counter() - start
    sim = result.get("sim_time_s", 0.0)
    print(f"{args.task} seed {args.seed}: {result['status']} ({result['reason']})")
    print(f"simulated {sim:.2f} s in {wall:.1f} s wall: real-time factor {sim / wall:.3f}")
    other = wall - sum(SPENT.values())
    for label, seconds in [*sorted(SPENT.items(), key=lambda kv: -kv[1]), ("other", other)]:
        print(f"  {label:8s} {seconds:8.1f} s  {100 * seconds / wall:5.1f} %")


class _Physics:
    """The mujoco module with a timed ``mj_step``."""

    def __getattr__(self, name: str) -> Any:
        import mujoco  # after paperhand has chosen the GL backend

        value = getattr(mujoco, name)
        return _timed("physics", value) if name == "mj_step" else value


if __name__ == "__main__":
    main()
