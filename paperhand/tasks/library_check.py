"""``paperhand validate`` on any file: a task is loaded in full; a library file of macros is
checked for its shape and includes (its macros are fully checked where a task calls them)."""

from __future__ import annotations

from pathlib import Path

from paperhand.tasks.catalog import Catalog
from paperhand.tasks.diagnostics import Diagnostic, Mark, TaskFileError
from paperhand.tasks.load import (
    LIBRARY_DIR,
    LIBRARY_PREFIX,
    check_shadowing,
    collect_includes,
    collect_macros,
    load_task,
)
from paperhand.tasks.schema import LIBRARY_SCHEMA, LibraryModel
from paperhand.tasks.source import YMap, load_file
from paperhand.tasks.validation import validate


def validate_file(path: Path, catalog: Catalog) -> str:
    """Validate a task or library file; returns ``"task"`` or ``"library"``."""
    if str(path).startswith(LIBRARY_PREFIX):
        path = LIBRARY_DIR / str(path).removeprefix(LIBRARY_PREFIX)
    if not path.is_file():
        raise TaskFileError([Diagnostic(Mark(str(path), 1, 1), "no such file",
                                        hint="check the path (shipped files: paperhand:NAME.yaml)")])
    doc, _ = load_file(path)
    if isinstance(doc, YMap) and doc.get("schema") == LIBRARY_SCHEMA:
        problems: list[Diagnostic] = []
        validate(LibraryModel, doc, "the library", problems.append, mark=Mark(str(path), 1, 1))
        macros: dict = {}
        collect_macros(doc, str(path), macros, problems.append)
        collect_includes(doc, str(path), macros, problems.append, [str(path.resolve())])
        check_shadowing(macros, catalog, problems.append)
        if problems:
            raise TaskFileError(problems)
        return "library"
    load_task(path, catalog)
    return "task"
