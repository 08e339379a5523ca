"""The macros of the shipped libraries (``paperhand:NAME.yaml``), read once."""

from __future__ import annotations

from functools import cache

from paperhand.tasks.load import LIBRARY_DIR, collect_macros
from paperhand.tasks.schema import LIBRARY_SCHEMA, MacroModel
from paperhand.tasks.source import YMap, load_file


@cache
def shipped_macros() -> dict[str, MacroModel]:
    found: dict[str, MacroModel] = {}
    for path in sorted(LIBRARY_DIR.glob("*.yaml")):
        doc, _ = load_file(path)
        if isinstance(doc, YMap) and doc.get("schema") == LIBRARY_SCHEMA:
            macros: dict = {}
            collect_macros(doc, str(path), macros, lambda diagnostic: None)
            found.update({name: macro.model for name, macro in macros.items()})
    return found
