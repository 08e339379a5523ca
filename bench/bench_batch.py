"""Speed-up of two workers over one on the same four trials, for each engine, and the Ray
engine's per-trial overhead against local processes.

Each configuration runs the same four sheet-separation trials (one card each, seeds 1–4)
into a fresh batch folder. Speed-up is the wall time of one worker over that of two; the
overhead per trial is the batch's wall time with one worker, less the trials' own wall time
(``wall_time_s`` in their rows), over the number of trials; each engine is started (the
forkserver, the Ray instance) before the clock starts. The Ray engine starts a local Ray
instance with two CPUs (skipped without Ray). Needs two free cores for a meaningful speed-up.

    OPENBLAS_NUM_THREADS=1 LP_NUM_THREADS=0 python bench/bench_batch.py
"""

from __future__ import annotations

import argparse
import importlib.util
import io
import json
import multiprocessing.forkserver
import os
import tempfile
import time
from pathlib import Path

from rich.console import Console

from paperhand.batching.command import new_plan
from paperhand.batching.engine import Engine, LocalEngine
from paperhand.batching.folder import BatchFolder
from paperhand.batching.runner import Settings, run_batch


def _engine(name: str) -> Engine:
    if name == "local":
        engine = LocalEngine()
        multiprocessing.forkserver.ensure_running()  # started outside the timing, as Ray is
        return engine
    import ray

    from paperhand.batching.ray_engine import RayEngine

    if not ray.is_initialized():
        os.environ["RAY_worker_niceness"] = "0"  # noqa: SIM112  (Ray spells it so; default 15)
        ray.init(address="local", num_cpus=2, include_dashboard=False, log_to_driver=False)
    return RayEngine(None, 1.0)


def _timed_batch(engine_name: str, workers: int, args: argparse.Namespace) -> dict[str, float]:
    with tempfile.TemporaryDirectory(prefix="bench-batch-") as scratch:
        folder = BatchFolder(Path(scratch) / "batch")
        seeds = list(range(1, args.trials + 1))
        plan = new_plan(args.task, seeds, {"sheets": str(args.sheets)}, False)
        quiet = Console(file=io.StringIO())
        engine = _engine(engine_name)
        began = time.perf_counter()
        code = run_batch(folder, plan, engine, Settings(workers, 0), quiet, quiet)
        wall = time.perf_counter() - began
        rows = folder.rows()
    if code != 0 or len(rows) != args.trials:
        raise SystemExit(f"{engine_name} ×{workers}: batch exit {code}, {len(rows)} rows")
    inside = sum(row["wall_time_s"] for row in rows)
    return {"wall_s": wall, "trial_wall_s": inside,
            "overhead_per_trial_s": (wall - inside) / args.trials if workers == 1 else None}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", default="sheet-separation")
    parser.add_argument("--trials", type=int, default=4)
    parser.add_argument("--sheets", type=int, default=1)
    args = parser.parse_args()
    engines = ["local"] + (["ray"] if importlib.util.find_spec("ray") else [])
    report: dict[str, dict] = {}
    for name in engines:
        one, two = _timed_batch(name, 1, args), _timed_batch(name, 2, args)
        report[name] = {"one_worker": one, "two_workers": two,
                        "speedup": one["wall_s"] / two["wall_s"]}
        print(f"{name:5}: 1 worker {one['wall_s']:.1f} s, 2 workers {two['wall_s']:.1f} s, "
              f"speed-up ×{report[name]['speedup']:.2f}; overhead per trial "
              f"{one['overhead_per_trial_s']:.2f} s")
    if "ray" in report:
        extra = (report["ray"]["one_worker"]["overhead_per_trial_s"]
                 - report["local"]["one_worker"]["overhead_per_trial_s"])
        report["ray_overhead_per_trial_over_local_s"] = extra
        print(f"Ray engine overhead per trial over local processes: {extra:.2f} s")
    print(json.dumps(report, indent=2))


if __name__ == "__main__":
    main()
