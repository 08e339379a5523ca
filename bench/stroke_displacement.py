"""How far one Table 1 feed stroke moves the top and second cards, over friction draws.

For each seed the world draws its frictions as a task would (μ0 0.35 ± 0.1 uniform by
default); the feed finger makes ``--strokes`` Table 1 strokes from rest, and ground truth
gives each card's rear-edge displacement at every stroke boundary. The report is the mean and
range, per stroke, of the top card's and the second card's displacement (the first stroke
includes the lead-in), and how far the tip's centre travels along the face while it touches
the top card. Senoo et al. report about a third of the card (~30 mm) per feed.
``--world k=v`` overrides a world parameter on top of the task's (``press_depth_mm=4``).

    python bench/stroke_displacement.py --draws 10 --strokes 3
"""

from __future__ import annotations

import argparse
import json

import numpy as np
import py_trees

import paperhand  # noqa: F401  (sets MUJOCO_GL before MuJoCo loads)
from paperhand.behaviours.context import RunContext
from paperhand.behaviours.primitives.feed import Feed, FeedParams
from paperhand.session import load
from paperhand.world.catalog import worlds


def _moved_mm(world) -> np.ndarray:
    rear, _ = world.truth._rear_and_lead(world.data)
    rest = np.array([world.geometry.rest_rear_d(i) for i in range(world.geometry.count)])
    return (rear - rest) * 1000.0


def _world_params(graph, world: dict[str, str]):
    values = graph.world_params.model_dump()
    values.update({k: json.loads(v) for k, v in world.items()})
    return type(graph.world_params)(**values)


def per_stroke(
    task: str, seed: int, strokes: int, overrides: dict[str, str], world_set: dict[str, str]
) -> tuple[np.ndarray, float]:
    """(strokes, 2): top and second card displacement made by each stroke, mm; and the tip's
    travel along the face while it touches the top card in the last stroke, mm."""
    graph = load(task, overrides)
    params = _world_params(graph, world_set)
    world = worlds()[graph.world].build(params, graph.sheet, seed)
    context = RunContext(robot=world.robot, sheet=graph.sheet)
    feed = Feed("feed", FeedParams(strokes=strokes))
    feed.setup(context=context)
    feed.tick_once()
    period = feed.stroke.sinusoid.period_s
    boundaries = [feed.stroke.start_s + k * period for k in range(strokes + 1)]
    seen = []
    along: list[float] = []
    last: list[float] = []
    site = world.model.site("feed_tip").id
    while feed.status == py_trees.common.Status.RUNNING:
        world.robot.advance()
        if boundaries and world.robot.time_s >= boundaries[0]:
            boundaries.pop(0)
            seen.append(_moved_mm(world)[:2])
            last, along = along, []
        if np.linalg.norm(world.robot.fingertip_force("feed")) > 0.0:
            along.append(float(world.data.site_xpos[site] @ world.geometry.d))
        feed.tick_once()
    world.close()
    start = np.zeros((1, 2))
    touched = (max(last) - min(last)) * 1000.0 if last else 0.0
    return np.diff(np.vstack([start, seen[1:]]), axis=0), touched


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", default="sheet-separation")
    parser.add_argument("--draws", type=int, default=10)
    parser.add_argument("--first-seed", type=int, default=1)
    parser.add_argument("--strokes", type=int, default=3)
    parser.add_argument("--set", action="append", default=[], help="task parameter k=v")
    parser.add_argument("--world", action="append", default=[], help="world parameter k=v")
    args = parser.parse_args()
    overrides = dict(item.split("=", 1) for item in args.set)
    world_set = dict(item.split("=", 1) for item in args.world)
    seeds = range(args.first_seed, args.first_seed + args.draws)
    runs = [per_stroke(args.task, s, args.strokes, overrides, world_set) for s in seeds]
    moved = np.array([m for m, _ in runs])
    touched = np.array([t for _, t in runs])
    print("stroke  top card mm (mean, min-max)   second card mm (mean, min-max)")
    for k in range(args.strokes):
        top, second = moved[:, k, 0], moved[:, k, 1]
        print(
            f"{k + 1:>6}  {top.mean():6.1f} ({top.min():5.1f}-{top.max():5.1f})"
            f"            {second.mean():6.1f} ({second.min():5.1f}-{second.max():5.1f})"
        )
    print(f"tip along the face while touching the top card, last stroke: {touched.mean():.1f} mm")
    print(json.dumps({"seeds": list(seeds), "per_stroke_mm": moved.round(2).tolist()}))


if __name__ == "__main__":
    main()
