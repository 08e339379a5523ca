"""The ``paperhand`` command line.

Exit codes: 0 success; 1 the task ran and failed; 2 invalid input (task file, arguments);
3 the run ended in ERROR (robot fault, missing world).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, NoReturn

import typer
from rich.console import Console

from paperhand.tasks.diagnostics import TaskFileError

if TYPE_CHECKING:
    from paperhand.tasks.graph import TaskGraph

app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    rich_markup_mode=None,
    help="Robot paper-handling tasks written as YAML task graphs of motion primitives.",
)
err = Console(stderr=True, highlight=False, soft_wrap=True)
out = Console(highlight=False, soft_wrap=True)


def _version(value: bool) -> None:
    if value:
        from importlib.metadata import version

        out.print(f"paperhand {version('paperhand')}", markup=False)
        raise typer.Exit()


@app.callback()
def _options(
    version: Annotated[bool, typer.Option("--version", callback=_version, is_eager=True,
                                          help="print the version and exit")] = False,
) -> None:
    """Robot paper-handling tasks written as YAML task graphs of motion primitives."""


def die(message: str, code: int = 2) -> NoReturn:
    err.print(f"paperhand: {message}", markup=False)
    raise typer.Exit(code)


def _overrides(values: list[str]) -> dict[str, str]:
    pairs: dict[str, str] = {}
    for item in values:
        key, sep, value = item.partition("=")
        if not sep or not key:
            die(f"--set expects KEY=VALUE, got '{item}'")
        pairs[key.strip()] = value.strip()
    return pairs


Overrides = Annotated[
    list[str] | None,
    typer.Option("--set", help="override a task parameter: --set sheets=5 (repeatable)"),
]


@app.command()
def validate(
    files: Annotated[list[str], typer.Argument(help="task or library files, or shipped task names")],
    format: Annotated[str, typer.Option("--format", "-f", help="text or json")] = "text",
) -> None:
    """Check task files; print every problem with file:line:col.

    Example: paperhand validate my_fold.yaml paperhand:folds.yaml squash-fold
    """
    from paperhand.catalog import default_catalog
    from paperhand.discover import validate_json
    from paperhand.tasks.library_check import validate_file
    from paperhand.tasks.load import shipped_task

    if format == "json":
        raise typer.Exit(validate_json(files))
    if format != "text":
        die(f"unknown --format '{format}'; choose text or json")

    bad = 0
    for file in files:
        shipped = None if Path(file).exists() else shipped_task(file)
        try:
            kind = validate_file(shipped or Path(file), default_catalog())
            out.print(f"{file}: ok ({kind})", markup=False)
        except TaskFileError as error:
            bad += 1
            err.print(str(error), markup=False)
    if bad:
        raise typer.Exit(2)


@app.command()
def tree(
    task: Annotated[str, typer.Argument(help="task file or shipped task name")],
    format: Annotated[str, typer.Option("--format", "-f",
                                        help="unicode, ascii, dot, svg, png, btcpp-xml or json")] = "unicode",
    output: Annotated[Path | None, typer.Option("-o", "--output", help="write to a file")] = None,
    overrides: Overrides = None,
    depth: Annotated[int | None, typer.Option(min=0, help="text views: levels shown")] = None,
    collapse: Annotated[bool, typer.Option(help="text views: fold macro calls")] = False,
) -> None:
    """Show the compiled behaviour tree of a task, with parameters and bounds.

    Example: paperhand tree valley-fold --format svg -o valley.svg
    """
    from paperhand.tasks.compiler import compile_task
    from paperhand.tree_views import render_tree

    graph = _load_or_die(task, overrides)
    if format == "json":
        from paperhand.discover import tree_json

        out.print(json.dumps(tree_json(compile_task(graph).root), indent=2), markup=False)
        return
    try:
        text = render_tree(compile_task(graph), format, graph.timeout_s, depth, collapse)
    except ValueError as error:
        die(str(error))
    if output is None:
        if isinstance(text, bytes):
            die(f"--format {format} is binary; write it to a file with -o FILE")
        out.print(text, markup=False)
    else:
        output.write_bytes(text if isinstance(text, bytes) else text.encode())
        err.print(f"wrote {output}", markup=False)


@app.command()
def primitives(
    name: Annotated[str | None, typer.Argument(help="only this primitive or condition")] = None,
    format: Annotated[str, typer.Option("--format", "-f", help="table or json")] = "table",
) -> None:
    """List every registered primitive and condition with its parameters.

    Example: paperhand primitives turning_up --format json
    """
    from paperhand.behaviours.registry import specs
    from paperhand.names import did_you_mean
    from paperhand.primitive_docs import describe_all, print_table

    if name is not None and name not in specs():
        die(f"no primitive or condition '{name}'; {did_you_mean(name, specs())}")
    if format == "json":
        entries = [e for e in describe_all() if name in (None, e["name"])]
        out.print(json.dumps(entries, indent=2), markup=False)
    elif format == "table":
        print_table(out, only=name)
    else:
        die(f"unknown --format '{format}'; choose table or json")


@app.command()
def schema(
    output: Annotated[Path | None, typer.Option("-o", "--output", help="write to a file")] = None,
) -> None:
    """Print a JSON Schema of the task language, for editor completion.

    Example: paperhand schema -o paperhand.schema.json
    """
    from paperhand.catalog import default_catalog
    from paperhand.tasks.json_schema import task_json_schema

    text = json.dumps(task_json_schema(default_catalog()), indent=2)
    if output is None:
        out.print(text, markup=False)
    else:
        output.write_text(text + "\n")
        err.print(f"wrote {output}", markup=False)


@app.command()
def tasks(
    format: Annotated[str, typer.Option("--format", "-f", help="text or json")] = "text",
) -> None:
    """List the shipped tasks (names usable in place of a file)."""
    from paperhand.discover import tasks_json
    from paperhand.tasks.load import LIBRARY_DIR
    from paperhand.tasks.source import load_file

    if format == "json":
        out.print(json.dumps(tasks_json(), indent=2), markup=False)
        return

    for path in sorted(LIBRARY_DIR.glob("*.yaml")):
        doc, _ = load_file(path)
        if isinstance(doc, dict) and doc.get("schema") == "paperhand/task@1":
            out.print(f"{doc.get('name', path.stem):24} {path.name}", markup=False)


@app.command()
def run(
    task: Annotated[str, typer.Argument(help="task file or shipped task name")],
    seed: Annotated[int, typer.Option(help="random seed of the world")] = 0,
    out_dir: Annotated[Path | None, typer.Option("--out", help="output folder")] = None,
    overrides: Overrides = None,
    trace: Annotated[bool, typer.Option(help="record a tick trace in the output folder")] = False,
    live: Annotated[bool, typer.Option(help="show the tree live in the terminal")] = False,
    video: Annotated[Path | None, typer.Option(help="write an mp4 of a camera")] = None,
    video_camera: Annotated[str | None, typer.Option(help="camera for --video")] = None,
    video_fps: Annotated[float, typer.Option(help="frames per simulated second")] = 30.0,
    force: Annotated[bool, typer.Option("--force", help="clear a non-empty --out folder")] = False,
    timeout: Annotated[float | None, typer.Option(
        "--timeout", min=0.001, help="bound on robot time, s (replaces timeout_s)")] = None,
) -> None:
    """Run a task in its simulated world and write OUT/result.json.

    Example: paperhand run sheet-separation --seed 1 --out runs/sep1
    """
    from paperhand.run_command import prepare_out_dir, run_command

    problem = prepare_out_dir(out_dir, force)
    if problem:
        die(problem)
    code = run_command(task, seed, out_dir, _overrides(overrides or []), trace=trace, live=live,
                       video=video, video_camera=video_camera, video_fps=video_fps,
                       timeout_s=timeout)
    raise typer.Exit(code)


@app.command()
def batch(
    task: Annotated[str | None, typer.Argument(help="task file or shipped task name")] = None,
    trials: Annotated[int, typer.Option(min=1, help="number of trials (seeds)")] = 10,
    workers: Annotated[int, typer.Option(min=1, help="trials running at once")] = 2,
    out_dir: Annotated[Path | None, typer.Option("--out", help="output folder")] = None,
    first_seed: Annotated[int, typer.Option(help="seed of the first trial")] = 1,
    overrides: Overrides = None,
    trace: Annotated[bool, typer.Option(help="record each trial's trace in its folder")] = False,
    engine: Annotated[str, typer.Option(help="local (processes) or ray (a Ray cluster)")] = "local",
    address: Annotated[str | None, typer.Option(help="Ray cluster address, HOST:PORT")] = None,
    cpus_per_trial: Annotated[float, typer.Option(min=0.01, help="CPUs a Ray trial asks for")] = 1.0,
    retries: Annotated[int, typer.Option(min=0, help="reruns of a trial whose worker died")] = 1,
    resume: Annotated[Path | None, typer.Option(help="continue the batch in this folder")] = None,
    allow_mixed: Annotated[bool, typer.Option(help="resume under another commit or task")] = False,
) -> None:
    """Run independent seeds in parallel, each into OUT/trials/seed-N/, and summarise them.

    OUT/trials.jsonl gets a row as each trial ends; OUT/summary.json holds the table and the
    provenance (commit, task hash, engine). After a crash or Ctrl-C, --resume OUT runs only the
    seeds without a finished result. --engine ray needs pip install 'paperhand[cluster]'.

    Example: paperhand batch sheet-separation --trials 20 --workers 2 --out runs/sep
    """
    from paperhand.batching.command import BatchArgs, BatchInputError, batch_command

    if resume is None and task is not None:
        _load_or_die(task, overrides)
    args = BatchArgs(task, trials, first_seed, _overrides(overrides or []), trace, out_dir,
                     resume, allow_mixed, engine, address, cpus_per_trial, workers, retries)
    try:
        code = batch_command(args, out, err)
    except BatchInputError as error:
        die(str(error))
    raise typer.Exit(code)


@app.command()
def table(
    batch_dir: Annotated[Path, typer.Argument(help="folder of a paperhand batch")],
    format: Annotated[str, typer.Option("--format", "-f", help="markdown, csv or json")] = "markdown",
) -> None:
    """Print a batch's table: successes with a 95 % Wilson interval, the task's error metric
    by ground truth and by vision, and vision's false successes and false failures.

    Example: paperhand table runs/sep --format csv
    """
    from paperhand.batching.folder import latest_rows
    from paperhand.batching.table import FORMATS, batch_table, render

    if format not in FORMATS:
        die(f"unknown --format '{format}'; choose {', '.join(FORMATS)}")
    rows = latest_rows(batch_dir)
    if not rows:
        die(f"{batch_dir} has no trial rows (trials.jsonl); make one with paperhand batch")
    out.print(render(batch_table(rows), format), markup=False)


@app.command()
def replay(
    run_dir: Annotated[Path, typer.Argument(help="output folder of a run made with --trace")],
    output: Annotated[Path | None, typer.Option("-o", "--output", help="HTML file")] = None,
) -> None:
    """Write a self-contained HTML report to step through a traced run.

    Example: paperhand replay runs/sep1 -o sep1.html
    """
    from paperhand.views.replay import write_report

    target = output or run_dir / "report.html"
    try:
        write_report(run_dir, target)
    except (FileNotFoundError, ValueError) as error:
        die(str(error))
    err.print(f"wrote {target}", markup=False)


@app.command()
def plot(
    run_dir: Annotated[Path, typer.Argument(help="a run made with --trace, or a batch folder")],
    start: Annotated[float | None, typer.Option("--from", help="window start, s")] = None,
    end: Annotated[float | None, typer.Option("--to", help="window end, s")] = None,
    output: Annotated[Path | None, typer.Option("-o", "--output", help="folder")] = None,
) -> None:
    """Draw the seeds' figures for a traced run as PNG files (default RUN/plots).

    --from/--to draw a time window, like Senoo Fig. 11's close-up. On a batch folder: the error
    metric's distribution and success against the randomised parameters (default DIR/plots).

    Example: paperhand plot runs/sep1 --from 9 --to 13
    """
    from paperhand.views.plots import plot_run

    if (run_dir / "trials.jsonl").is_file():
        from paperhand.views.batch_plots import plot_batch

        for path in plot_batch(run_dir, output):
            out.print(str(path), markup=False)
        return

    window = None
    if start is not None or end is not None:
        window = (start if start is not None else 0.0, end if end is not None else float("inf"))
    try:
        paths = plot_run(run_dir, output, window_s=window)
    except (FileNotFoundError, ValueError) as error:
        die(str(error))
    for path in paths:
        out.print(str(path), markup=False)


def _register_discovery() -> None:
    from paperhand import discover

    for command in (discover.macros, discover.worlds, discover.show):
        app.command()(command)


_register_discovery()


def _load_or_die(task: str, overrides: list[str] | None) -> TaskGraph:
    from paperhand.session import TaskNotFound, load

    try:
        return load(task, _overrides(overrides or []))
    except TaskNotFound as error:
        die(str(error))
    except TaskFileError as error:
        err.print(str(error), markup=False)
        raise typer.Exit(2) from None


def main() -> None:
    try:
        app()
    except TaskFileError as error:
        err.print(str(error), markup=False)
        sys.exit(2)
    except KeyboardInterrupt:
        err.print("paperhand: interrupted", markup=False)
        sys.exit(130)


if __name__ == "__main__":
    main()
