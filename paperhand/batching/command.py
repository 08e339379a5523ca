"""``paperhand batch``'s arguments to a plan, an engine and a folder; bad input is exit 2."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from rich.console import Console

from paperhand.batching.engine import Engine, LocalEngine
from paperhand.batching.folder import BatchFolder, FolderBusy
from paperhand.batching.provenance import task_hash
from paperhand.batching.runner import MixedVersions, Settings, check_same_version, run_batch

ENGINES = ("local", "ray")


class BatchInputError(Exception):
    pass


@dataclass(frozen=True)
class BatchArgs:
    task: str | None
    trials: int
    first_seed: int
    overrides: dict[str, str]
    trace: bool
    out_dir: Path | None
    resume: Path | None
    allow_mixed: bool
    engine: str
    address: str | None
    cpus_per_trial: float
    workers: int
    retries: int


def new_plan(task: str, seeds: list[int], overrides: dict[str, str], trace: bool) -> dict[str, Any]:
    """What the batch runs, fixed when it starts. A shipped task goes to workers by name, so
    that any node with paperhand installed finds it; a task file by its absolute path."""
    from paperhand.session import load, resolve_task

    task_file = resolve_task(task).resolve()
    graph = load(task, overrides)
    return {"task": task if not Path(task).is_file() else str(Path(task).resolve()),
            "task_name": graph.name, "task_file": str(task_file),
            "task_hash": task_hash(task_file), "seeds": seeds, "overrides": overrides,
            "trace": trace, "runs": []}


def make_engine(args: BatchArgs) -> Engine:
    if args.engine == "local":
        if args.address is not None:
            raise BatchInputError("--address is for --engine ray; leave it out for local runs")
        return LocalEngine()
    if args.engine == "ray":
        from paperhand.batching.ray_engine import RayEngine, RayMissing

        try:
            return RayEngine(args.address, args.cpus_per_trial)
        except RayMissing as error:
            raise BatchInputError(str(error)) from None
        except ConnectionError as error:
            raise BatchInputError(f"cannot reach the Ray cluster at {args.address}: {error}; "
                                  "start it with `ray start --head` or fix --address") from None
    raise BatchInputError(f"unknown --engine '{args.engine}'; choose {' or '.join(ENGINES)}")


def _folder_for(args: BatchArgs) -> BatchFolder:
    if args.resume is not None:
        if args.task is not None or args.out_dir is not None:
            raise BatchInputError("--resume DIR continues the batch in DIR with its own task and "
                                  "folder; leave out TASK and --out")
        if not BatchFolder(args.resume).exists():
            raise BatchInputError(f"{args.resume} holds no batch (no batch.json) to resume")
        return BatchFolder(args.resume)
    if args.task is None:
        raise BatchInputError("give a TASK to start a batch, or --resume DIR to continue one")
    return BatchFolder(args.out_dir or Path("runs") / f"batch-{Path(args.task).stem}")


def _plan_for(args: BatchArgs, folder: BatchFolder) -> dict[str, Any]:
    if args.resume is not None:
        plan = folder.read_plan()
        try:
            check_same_version(plan, task_hash(Path(plan["task_file"])), args.allow_mixed)
        except MixedVersions as error:
            raise BatchInputError(str(error)) from None
        return plan
    if folder.exists():
        raise BatchInputError(f"{folder.directory} already holds a batch; continue it with "
                              f"--resume {folder.directory}, or choose another --out")
    assert args.task is not None
    seeds = list(range(args.first_seed, args.first_seed + args.trials))
    return new_plan(args.task, seeds, args.overrides, args.trace)


def batch_command(args: BatchArgs, out: Console, err: Console) -> int:
    folder = _folder_for(args)
    engine = make_engine(args)
    try:
        with folder.locked():
            plan = _plan_for(args, folder)
            return run_batch(folder, plan, engine, Settings(args.workers, args.retries), out, err)
    except FolderBusy as error:
        raise BatchInputError(str(error)) from None
