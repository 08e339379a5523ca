"""``paperhand validate`` on any file: a task is loaded in full; a library file of macros is
checked as thoroughly: every macro body is expanded with its parameters standing for any value
of their declared types, so primitives, parameters, types, placeholders and composites are
checked with positions in the library file."""

from __future__ import annotations

from pathlib import Path

from paperhand.tasks.catalog import Catalog
from paperhand.tasks.diagnostics import Diagnostic, Mark, TaskFileError
from paperhand.tasks.expand import Macro, NodeExpander
from paperhand.tasks.load import (
    LIBRARY_DIR,
    LIBRARY_PREFIX,
    check_shadowing,
    collect_includes,
    collect_macros,
    load_task,
    shipped_task_hint,
)
from paperhand.tasks.schema import LIBRARY_SCHEMA, LibraryModel
from paperhand.tasks.source import YMap, load_file
from paperhand.tasks.validation import validate


def validate_file(path: Path, catalog: Catalog) -> str:
    """Validate a task or library file; returns ``"task"`` or ``"library"``."""
    if str(path).startswith(LIBRARY_PREFIX):
        path = LIBRARY_DIR / str(path).removeprefix(LIBRARY_PREFIX)
    if not path.is_file():
        hint = shipped_task_hint(str(path))
        if not hint.startswith("did you"):
            hint = "check the path (shipped files: paperhand:NAME.yaml, shipped tasks by name)"
        raise TaskFileError([Diagnostic(Mark(str(path), 1, 1), "no such file", hint=hint)])
    doc, _ = load_file(path)
    if isinstance(doc, YMap) and doc.get("schema") == LIBRARY_SCHEMA:
        problems: list[Diagnostic] = []
        validate(LibraryModel, doc, "the library", problems.append, mark=Mark(str(path), 1, 1))
        own: dict[str, Macro] = {}
        collect_macros(doc, str(path), own, problems.append)
        macros = dict(own)
        included = collect_includes(doc, str(path), macros, problems.append,
                                    [str(path.resolve())])
        check_shadowing(macros, catalog, problems.append)
        context = {"points": None, "colours": catalog.colours or None, "sheet": None,
                   "markers": None}
        expander = NodeExpander(catalog, "", macros, None, context, problems.append)
        expander.includes_failed = not included
        for macro in own.values():
            expander.check_macro(macro)
        if problems:
            raise TaskFileError(problems)
        return "library"
    load_task(path, catalog)
    return "task"
