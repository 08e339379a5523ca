"""Commands that show what a task may use: ``macros``, ``worlds``, ``show``, and the JSON
forms of ``validate``, ``tasks`` and ``tree``. Registered on the command line by ``cli``."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Any

import py_trees
import typer
from rich.console import Console

from paperhand.tasks.diagnostics import Diagnostic, TaskFileError

out = Console(highlight=False, soft_wrap=True)
err = Console(stderr=True, highlight=False, soft_wrap=True)
Format = Annotated[str, typer.Option("--format", "-f", help="text or json")]


def _check_format(format: str) -> None:
    if format not in ("text", "json"):
        err.print(f"paperhand: unknown --format '{format}'; choose text or json", markup=False)
        raise typer.Exit(2)


def _macro_entries(files: list[str]) -> list[dict[str, Any]]:
    from paperhand.tasks.expand import Macro
    from paperhand.tasks.load import LIBRARY_DIR, collect_includes, collect_macros
    from paperhand.tasks.source import YMap, load_file

    sources = [str(p) for p in sorted(LIBRARY_DIR.glob("*.yaml"))] + files
    entries: dict[str, dict[str, Any]] = {}
    for source in sources:
        doc, _ = load_file(source)
        if not isinstance(doc, YMap):
            continue
        macros: dict[str, Macro] = {}
        collect_macros(doc, source, macros, lambda diagnostic: None)
        collect_includes(doc, source, macros, lambda diagnostic: None,
                         [str(Path(source).resolve())])
        for name, macro in macros.items():
            entries.setdefault(name, {
                "name": name, "doc": macro.model.doc, "file": macro.mark.file,
                "params": [{"name": p, "type": d.type, "default": d.default, "doc": d.doc}
                           for p, d in macro.model.params.items()]})
    return list(entries.values())


def macros(
    files: Annotated[list[str] | None, typer.Argument(
        help="task or library files whose own and included macros to list too")] = None,
    format: Format = "text",
) -> None:
    """List the shipped macros, and those of FILES and their includes, with parameters.

    Example: paperhand macros my-fold.yaml
    """
    _check_format(format)
    entries = _macro_entries(list(files or []))
    if format == "json":
        out.print(json.dumps(entries, indent=2), markup=False)
        return
    for entry in entries:
        params = ", ".join(f"{p['name']}: {p['type']}" + (f" = {p['default']}"
                           if p["default"] is not None else "") for p in entry["params"])
        out.print(f"{entry['name']}({params})  [{Path(entry['file']).name}]", markup=False)
        if entry["doc"]:
            out.print(f"    {entry['doc']}", markup=False)


def worlds(format: Format = "text") -> None:
    """List the worlds a task may name, with their robot and parameters.

    Example: paperhand worlds --format json
    """
    from paperhand.catalog import default_catalog
    from paperhand.primitive_docs import describe_params, param_lines

    _check_format(format)
    entries = [{"name": name, "robot": info.robot, "summary": info.summary,
                "params": describe_params(info.params)}
               for name, info in default_catalog().worlds.items()]
    if format == "json":
        out.print(json.dumps(entries, indent=2), markup=False)
        return
    for entry in entries:
        out.print(f"{entry['name']}  (robot {entry['robot']}): {entry['summary']}", markup=False)
        for line in param_lines(entry["params"]):
            out.print(f"    {line}", markup=False)


def show(task: Annotated[str, typer.Argument(help="a shipped task's name")]) -> None:
    """Print a shipped task's YAML, to read or to copy as a start.

    Example: paperhand show valley-fold > my-fold.yaml
    """
    from paperhand.tasks.load import shipped_task, shipped_task_hint

    path = shipped_task(task)
    if path is None:
        err.print(f"paperhand: no shipped task '{task}'; {shipped_task_hint(task)}",
                  markup=False)
        raise typer.Exit(2)
    out.print(path.read_text(encoding="utf-8"), markup=False, end="")


def diagnostic_json(diagnostic: Diagnostic) -> dict[str, Any]:
    mark = diagnostic.mark
    return {"file": mark.file, "line": mark.line, "col": mark.col, "message": diagnostic.message,
            "expected": diagnostic.expected, "found": diagnostic.found, "hint": diagnostic.hint}


def validate_json(files: list[str]) -> int:
    """``validate --format json``: one object per file; returns the exit code."""
    from paperhand.catalog import default_catalog
    from paperhand.tasks.library_check import validate_file
    from paperhand.tasks.load import shipped_task

    results, bad = [], 0
    for file in files:
        shipped = None if Path(file).exists() else shipped_task(file)
        try:
            kind = validate_file(shipped or Path(file), default_catalog())
            results.append({"file": file, "ok": True, "kind": kind, "errors": []})
        except TaskFileError as error:
            bad += 1
            results.append({"file": file, "ok": False, "kind": None,
                            "errors": [diagnostic_json(d) for d in error.diagnostics]})
    out.print(json.dumps(results, indent=2), markup=False)
    return 2 if bad else 0


def tasks_json() -> list[dict[str, Any]]:
    from paperhand.tasks.load import LIBRARY_DIR
    from paperhand.tasks.source import load_file

    found = []
    for path in sorted(LIBRARY_DIR.glob("*.yaml")):
        doc, _ = load_file(path)
        if isinstance(doc, dict) and doc.get("schema") == "paperhand/task@1":
            found.append({"name": doc.get("name", path.stem), "file": path.name,
                          "robot": doc.get("robot"), "description": doc.get("description", "")})
    return found


def tree_json(root: py_trees.behaviour.Behaviour) -> dict[str, Any]:
    """A compiled tree as nested ``{name, type, children}``."""
    return {"name": root.name, "type": type(root).__name__,
            "children": [tree_json(child) for child in root.children]}
