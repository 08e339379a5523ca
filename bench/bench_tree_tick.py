"""What the task language costs at run time: loading, compiling and ticking a tree.

Baseline in the same run: a hand-built py_trees tree of the same number of nodes, made of
py_trees' own trivial behaviours. Reported: load+compile time per shipped task, and µs per
tick of a compiled control-flow tree against the baseline (a ratio).

    python bench/bench_tree_tick.py [--ticks 20000]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import py_trees

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from doubles import ScriptedHandArm, double_catalog

from paperhand.behaviours.context import RunContext
from paperhand.catalog import default_catalog
from paperhand.tasks.compiler import compile_task
from paperhand.tasks.diagnostics import TaskFileError
from paperhand.tasks.load import LIBRARY_DIR, load_task

TREE = """\
schema: paperhand/task@1
name: bench
robot: test-double
world: {name: test-table}
sheet: {size_mm: [150, 150], corners: {A: [0, 0], C: [150, 150]}}
steps:
  - repeat:
      - guard: {not: {t_flag: stop}}
        steps:
          - {do: t_work, with: {duration_s: 1000}, timeout_s: 2000, retry: 1,
             expect: {t_flag: never}}
    until: {t_flag: never}
"""


def _time_per_tick(tree: py_trees.trees.BehaviourTree, robot: ScriptedHandArm | None,
                   ticks: int) -> float:
    start = time.perf_counter()
    for _ in range(ticks):
        tree.tick()
        if robot is not None:
            robot.advance()
    return (time.perf_counter() - start) / ticks


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ticks", type=int, default=20000)
    args = parser.parse_args()

    catalog = default_catalog()
    print("load + validate + expand + compile, per shipped task:")
    for path in sorted(LIBRARY_DIR.glob("*.yaml")):
        text = path.read_text()
        if "paperhand/task@1" not in text:
            continue
        try:
            compile_task(load_task(path, catalog))
        except TaskFileError as error:
            print(f"  {path.name:28} invalid here: {error.diagnostics[0].message}")
            continue
        start = time.perf_counter()
        runs = 20
        for _ in range(runs):
            tree = compile_task(load_task(path, catalog))
        per = (time.perf_counter() - start) / runs
        nodes = sum(1 for _ in tree.root.iterate())
        print(f"  {path.name:28} {per * 1e3:7.2f} ms  ({nodes} nodes)")

    source = Path("/tmp/paperhand-bench-tree.yaml")
    source.write_text(TREE)
    graph = load_task(source, double_catalog())
    compiled = compile_task(graph)
    robot = ScriptedHandArm(decision_period_s=0.005)
    compiled.setup(context=RunContext(robot=robot, sheet=graph.sheet))
    visited = sum(1 for _ in compiled.root.iterate())
    ours = _time_per_tick(compiled, robot, args.ticks)

    chain: py_trees.behaviour.Behaviour = py_trees.behaviours.Running(name="leaf")
    for i in range(visited - 1):
        chain = py_trees.decorators.PassThrough(name=f"d{i}", child=chain)
    baseline_tree = py_trees.trees.BehaviourTree(chain)
    baseline = _time_per_tick(baseline_tree, None, args.ticks)
    print(f"tick of a compiled {visited}-node tree: {ours * 1e6:.1f} µs "
          f"({ours / visited * 1e6:.1f} µs per node)")
    print(f"baseline py_trees chain of {visited} nodes: {baseline * 1e6:.1f} µs")
    print(f"ratio compiled / baseline: {ours / baseline:.2f}")


if __name__ == "__main__":
    main()
