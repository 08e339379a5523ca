"""Values of declared macro and task parameters (``type: point``, ``number`` ...)."""

from __future__ import annotations

import json
import re
from collections.abc import Collection
from typing import Any

from paperhand.names import did_you_mean
from paperhand.tasks.schema import ParamType
from paperhand.tasks.substitute import Free

_YAML_FLOAT = re.compile(r"[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?")

_PYTHON_TYPES: dict[str, tuple[type, ...]] = {
    "number": (int, float),
    "integer": (int,),
    "boolean": (bool,),
    "string": (str,),
    "point": (str,),
    "colour": (str,),
}


def a(kind: str) -> str:
    """``a number``, ``an integer``."""
    return f"{'an' if kind[:1] in 'aeiou' else 'a'} {kind}"


def type_error(
    kind: ParamType, value: Any, points: Collection[str] | None, colours: Collection[str]
) -> str | None:
    """Why ``value`` is not a valid ``kind``, or None when it is (``points=None``: any name)."""
    if isinstance(value, Free):
        if value.type in (kind, "any") or (kind == "number" and value.type == "integer"):
            return None
        return f"expected {a(kind)}, found the {value.type} parameter '{value}'"
    wanted = _PYTHON_TYPES[kind]
    if isinstance(value, bool) and bool not in wanted:
        return f"expected {a(kind)}, found the boolean {str(value).lower()}"
    if not isinstance(value, wanted):
        found = "the text" if isinstance(value, str) else type(value).__name__
        return f"expected {a(kind)}, found {found} {value!r}"
    if kind == "point" and points is not None and value not in points:
        return f"unknown point '{value}'; {did_you_mean(value, points)}"
    if kind == "colour" and colours and value not in colours:
        return f"unknown colour '{value}'; {did_you_mean(value, colours)}"
    return None


def parse_override(kind: ParamType, text: str) -> Any:
    """A ``--set key=value`` string as a value of ``kind``.

    Numbers are read as YAML or JSON writes them (``1e9``, ``2.5``, ``-3``); booleans only as
    ``true``/``false``; anything else stays text, for :func:`type_error` to refuse.
    """
    if kind in ("string", "point", "colour"):
        return text
    if kind == "boolean":
        return {"true": True, "false": False}.get(text, text)
    try:
        value = json.loads(text)
    except ValueError:
        value = float(text) if _YAML_FLOAT.fullmatch(text) else text
    if isinstance(value, bool) or not isinstance(value, int | float):
        return text
    if kind == "number":
        return float(value)
    return value
