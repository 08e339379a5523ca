"""Load a task file into a validated, expanded :class:`TaskGraph`.

The path of a document: safe YAML with marks (:mod:`source`) → task parameters substituted →
shape checked per construct (:mod:`schema`) → robot, world, sheet and includes resolved →
nodes expanded (:mod:`expand`). Every problem found on the way is collected; if there are
any, one :class:`TaskFileError` lists them all.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from paperhand.sheet import SheetSpec
from paperhand.tasks.catalog import Catalog
from paperhand.tasks.diagnostics import Diagnostic, Mark, TaskFileError, did_you_mean
from paperhand.tasks.expand import Macro, NodeExpander, Scope
from paperhand.tasks.graph import TaskGraph
from paperhand.tasks.points import check_inside, resolve_points
from paperhand.tasks.schema import (
    LIBRARY_SCHEMA,
    TASK_SCHEMA,
    LibraryModel,
    MacroModel,
    ParamDecl,
    SheetModel,
    StackModel,
    TaskModel,
)
from paperhand.tasks.source import YMap, load_file
from paperhand.tasks.substitute import Bound, Free, substitute
from paperhand.tasks.typed_values import a, parse_override, type_error
from paperhand.tasks.validation import validate
from paperhand.tasks.world_points import check_world_points

LIBRARY_DIR = Path(__file__).parent / "library"
LIBRARY_PREFIX = "paperhand:"


class _Collector:
    def __init__(self) -> None:
        self.diagnostics: list[Diagnostic] = []

    def __call__(self, diagnostic: Diagnostic) -> None:
        self.diagnostics.append(diagnostic)


def shipped_task(name: str) -> Path | None:
    """The shipped task file named ``name`` (``valley-fold`` or ``valley_fold``), if any."""
    stem = name.removesuffix(".yaml").replace("-", "_")
    path = LIBRARY_DIR / f"{stem}.yaml"
    return path if path.is_file() else None


def shipped_task_hint(name: str) -> str:
    """A did-you-mean among the shipped task names, or where to find them."""
    names = [p.stem.replace("_", "-") for p in LIBRARY_DIR.glob("*.yaml")
             if f"schema: {TASK_SCHEMA}" in p.read_text(encoding="utf-8", errors="replace")]
    close = did_you_mean(Path(name).stem.replace("_", "-"), names)
    return close if close.startswith("did you") else "`paperhand tasks` lists the shipped ones"


def load_task(
    path: str | os.PathLike[str], catalog: Catalog, overrides: Mapping[str, str] | None = None
) -> TaskGraph:
    """Validate and expand a task file; raises :class:`TaskFileError` listing every problem."""
    report = _Collector()
    graph = _load(str(path), catalog, dict(overrides or {}), report)
    if report.diagnostics or graph is None:
        raise TaskFileError(report.diagnostics)
    return graph


def _load(path: str, catalog: Catalog, overrides: dict[str, str], report: _Collector,
          ) -> TaskGraph | None:
    doc, _ = load_file(path)
    top = Mark(path, 1, 1)
    if not isinstance(doc, YMap):
        report(Diagnostic(top, "a task file must be a mapping", expected="schema: paperhand/task@1"
                          " followed by name, robot, world, sheet or stack, steps"))
        return None
    if doc.get("schema") == LIBRARY_SCHEMA:
        report(Diagnostic(doc.value_marks["schema"], "this is a library of macros, not a task",
                          expected=f"schema: {TASK_SCHEMA}",
                          hint="include it from a task with `include: [this-file.yaml]`"))
        return None
    bindings = _task_params(doc, overrides, report)
    doc, _ = substitute(doc, bindings, doc.mark, report, skip=frozenset({"macros", "params"}))
    model = validate(TaskModel, doc, "the task", report, mark=top)
    robot = doc.get("robot") if isinstance(doc.get("robot"), str) else ""
    if robot and robot not in catalog.robots:
        report(Diagnostic(doc.value_marks["robot"], f"unknown robot '{robot}'",
                          hint=did_you_mean(robot, catalog.robots)))
        robot = ""
    sheet = _sheet(doc, catalog, report)
    context = {"points": set(sheet.points) if sheet else None, "colours": catalog.colours or None,
               "sheet": sheet, "markers": set(sheet.markers) if sheet else None}
    world_params = _world(doc, catalog, robot, context, report)
    macros: dict[str, Macro] = {}
    collect_macros(doc, path, macros, report)
    included = collect_includes(doc, path, macros, report, [os.path.abspath(path)])
    check_shadowing(macros, catalog, report)
    expander = NodeExpander(catalog, robot, macros, context["points"], context, report)
    expander.includes_failed = not included
    steps = expander.nodes(doc.get("steps", []), doc.value_marks.get("steps", top), Scope())
    success = expander.conditions_list(doc.get("success", []), doc.value_marks.get("success", top))
    if model is None or sheet is None or world_params is None:
        return None
    return TaskGraph(
        name=model.name, source=path, description=model.description, robot=model.robot,
        world=model.world.name, world_params=world_params, sheet=sheet, steps=steps,
        success=success, timeout_s=model.timeout_s,
        params={k: b.value for k, b in bindings.items()},
    )


def _task_params(doc: YMap, overrides: dict[str, str], report: _Collector) -> dict[str, Bound]:
    raw = doc.get("params", {})
    where = doc.value_marks.get("params", doc.mark)
    declared: dict[str, ParamDecl] = {}
    failed: set[str] = set()
    if isinstance(raw, dict):
        for name, value in raw.items():
            decl = validate(ParamDecl, value, f"task parameter '{name}'", report,
                            mark=raw.value_marks.get(name, where))
            if decl:
                declared[name] = decl
            else:
                failed.add(name)
    for name in overrides:
        if name not in declared and name not in failed:
            close = did_you_mean(name, declared)
            report(Diagnostic(where, f"--set {name}=...: the task has no parameter '{name}'",
                              expected=", ".join(declared) or "no parameters",
                              hint=close if close.startswith("did you") else
                              f"declare it: `params: {{{name}: {{type: number, default: ...}}}}`"
                              f", and write \"${{{name}}}\" where its value goes"))
    bindings = {name: Bound(Free.unknown(name), where) for name in failed}
    for name, decl in declared.items():
        mark = raw.value_marks.get(name, where)
        value = parse_override(decl.type, overrides[name]) if name in overrides else decl.default
        if value is None:
            report(Diagnostic(mark, f"task parameter '{name}' has no default",
                              hint=f"add `default:` or run with --set {name}=VALUE"))
            continue
        problem = type_error(decl.type, value, _point_names(doc), frozenset())
        if problem and decl.type != "point":
            source = f"--set {name}={overrides[name]}" if name in overrides else "its default"
            report(Diagnostic(mark, f"task parameter '{name}' ({source}): {problem}",
                              hint=f"give {name} {a(decl.type)}"))
            bindings[name] = Bound(Free(name, decl.type), mark)  # one error, not one per use
            continue
        bindings[name] = Bound(value, mark)
    return bindings


def _point_names(doc: YMap) -> set[str]:
    sheet = doc.get("sheet")
    if not isinstance(sheet, dict):
        return set()
    names: set[str] = set()
    for key in ("corners", "points"):
        if isinstance(sheet.get(key), dict):
            names.update(sheet[key])
    return names


def _sheet(doc: YMap, catalog: Catalog, report: _Collector) -> SheetSpec | None:
    if isinstance(doc.get("stack"), dict) and "sheet" not in doc:
        stack = validate(StackModel, doc["stack"], "stack", report)
        if stack is None:
            return None
        return SheetSpec(size_mm=stack.size_mm, kind="stack", count=stack.count,
                         thickness_mm=stack.thickness_mm, mass_g=stack.mass_g)
    raw = doc.get("sheet")
    if not isinstance(raw, dict):
        return None
    sheet = validate(SheetModel, raw, "sheet", report)
    if sheet is None:
        return None
    definitions: dict[str, Any] = {}
    marks: dict[str, Mark] = {}
    for key in ("corners", "points"):
        block = raw.get(key)
        for name in block or {}:
            mark = block.key_marks.get(name, block.mark)
            if name in definitions:
                report(Diagnostic(mark, f"point '{name}' is defined twice",
                                  found=f"also at {marks[name]}", hint="rename one of them"))
            definitions[name], marks[name] = block[name], mark
    points = resolve_points(definitions, lambda n: marks.get(n, raw.mark), report)
    check_inside(points, sheet.size_mm, lambda n: marks[n], report)
    markers = raw.get("markers") or {}
    for name, colour in markers.items():
        mark = markers.value_marks.get(name, raw.mark)
        if name not in definitions:
            report(Diagnostic(markers.key_marks.get(name, mark), f"marker on unknown point '{name}'",
                              hint=did_you_mean(name, definitions)))
        if catalog.colours and colour not in catalog.colours:
            report(Diagnostic(mark, f"unknown marker colour '{colour}'",
                              hint=did_you_mean(str(colour), catalog.colours)))
    return SheetSpec(size_mm=sheet.size_mm, points=points, markers=dict(markers),
                     thickness_mm=sheet.thickness_mm, mass_g=sheet.mass_g)


def _world(doc: YMap, catalog: Catalog, robot: str, context: dict[str, Any],
           report: _Collector) -> Any:
    raw = doc.get("world")
    if not isinstance(raw, dict):
        return None
    name = raw.get("name")
    mark = raw.value_marks.get("name", raw.mark)
    info = catalog.worlds.get(name)
    if info is None:
        report(Diagnostic(mark, f"unknown world '{name}'", hint=did_you_mean(str(name),
                                                                              catalog.worlds)))
        return None
    if robot and info.robot != robot:
        report(Diagnostic(mark, f"world '{name}' provides robot '{info.robot}', not '{robot}'",
                          hint=f"set `robot: {info.robot}` or choose another world"))
    params = raw.get("with", {})
    if context["points"] is not None:
        check_world_points(info.params, params, context["points"], str(name), mark, report)
    names_checked = {**context, "points": None, "markers": None}
    return validate(info.params, params, f"parameters of world '{name}'", report, names_checked,
                    mark=raw.value_marks.get("with", raw.mark))


def collect_macros(doc: YMap, path: str, macros: dict[str, Macro], report: _Collector) -> None:
    raw = doc.get("macros")
    if not isinstance(raw, dict):
        return
    for name, body in raw.items():
        mark = raw.key_marks.get(name, raw.mark)
        if name in macros:
            report(Diagnostic(mark, f"macro '{name}' is defined twice",
                              found=f"also at {macros[name].mark}", hint="rename one of them"))
            continue
        model = validate(MacroModel, body, f"macro '{name}'", report,
                         mark=raw.value_marks.get(name, mark))
        if model is not None:
            macros[name] = Macro(name, _checked_defaults(name, model, body, report), body, mark)


def _checked_defaults(name: str, model: MacroModel, body: YMap, report: _Collector,
                      ) -> MacroModel:
    """``model`` with each default of the wrong type reported and replaced by a
    :class:`Free` stand-in, so that it is reported once, not at every call."""
    params = body.get("params") or {}
    fixed = dict(model.params)
    for param, decl in model.params.items():
        if decl.default is None:
            continue
        problem = type_error(decl.type, decl.default, None, frozenset())
        if problem:
            fixed[param] = decl.model_copy(update={"default": Free(param, decl.type)})
            entry = params.get(param)
            where = entry.value_marks.get("default", entry.mark) if isinstance(entry, YMap) \
                else params.value_marks.get(param, body.mark)
            report(Diagnostic(where, f"default of parameter '{param}' of macro '{name}': {problem}",
                              hint=f"give `default:` {a(decl.type)}, or remove it"))
    return model.model_copy(update={"params": fixed})


def check_shadowing(macros: dict[str, Macro], catalog: Catalog, report: _Collector) -> None:
    """A macro may not take the name of a primitive or condition: a call would be ambiguous."""
    for name, macro in macros.items():
        if name in catalog.nodes:
            report(Diagnostic(macro.mark, f"macro '{name}' has the name of a registered "
                              f"{catalog.nodes[name].kind}", hint=f"rename the macro, e.g. "
                              f"'{name}_steps'"))


def _resolve_include(entry: str, including: str) -> Path:
    if entry.startswith(LIBRARY_PREFIX):
        return LIBRARY_DIR / entry.removeprefix(LIBRARY_PREFIX)
    return Path(including).parent / entry


def collect_includes(doc: YMap, path: str, macros: dict[str, Macro], report: _Collector,
                     chain: list[str]) -> bool:
    """Add the macros of every included file; False when one of them could not be read."""
    raw = doc.get("include")
    if not isinstance(raw, list):
        return raw is None
    return all([_include(entry, raw.item_marks[i], path, macros, report, chain)
                for i, entry in enumerate(raw)])


def _include_hint(entry: str, target: Path) -> str:
    if entry.startswith(LIBRARY_PREFIX):
        names = [f"{LIBRARY_PREFIX}{p.name}" for p in LIBRARY_DIR.glob("*.yaml")]
    else:
        folder = target.parent
        names = [str(Path(entry).parent / p.name) if Path(entry).parent != Path(".") else p.name
                 for p in folder.glob("*.y*ml") if _is_library(p)] if folder.is_dir() else []
    return did_you_mean(entry, names) if names else "check the path"


def _is_library(path: Path) -> bool:
    try:
        return LIBRARY_SCHEMA in path.read_text(encoding="utf-8", errors="replace")[:4000]
    except OSError:
        return False


def _include(entry: Any, mark: Mark, path: str, macros: dict[str, Macro], report: _Collector,
             chain: list[str]) -> bool:
    if not isinstance(entry, str):
        report(Diagnostic(mark, "an include is a file path", found=repr(entry)))
        return False
    target = _resolve_include(entry, path)
    absolute = os.path.abspath(target)
    if absolute in chain:
        cycle = " → ".join(os.path.basename(p) for p in [*chain[chain.index(absolute):],
                                                          absolute])
        report(Diagnostic(mark, f"include cycle: {cycle}", hint="remove one of the includes"))
        return True
    if not target.is_file():
        report(Diagnostic(mark, f"included file not found: {entry}",
                          expected=f"a file relative to {os.path.dirname(path) or '.'}, or "
                          f"{LIBRARY_PREFIX}NAME.yaml for a shipped library file",
                          found=str(target), hint=_include_hint(entry, target)))
        return False
    try:
        included, _ = load_file(str(target))
    except TaskFileError as error:
        for diagnostic in error.diagnostics:
            report(diagnostic)
        return False
    if validate(LibraryModel, included, f"library {entry}", report,
                mark=Mark(str(target), 1, 1)) is None:
        return False
    collect_macros(included, str(target), macros, report)
    return collect_includes(included, str(target), macros, report, [*chain, absolute])
