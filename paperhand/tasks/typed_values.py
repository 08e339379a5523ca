"""Values of declared macro and task parameters (``type: point``, ``number`` ...)."""

from __future__ import annotations

from collections.abc import Collection
from typing import Any

import yaml

from paperhand.names import did_you_mean
from paperhand.tasks.schema import ParamType

_PYTHON_TYPES: dict[str, tuple[type, ...]] = {
    "number": (int, float),
    "integer": (int,),
    "boolean": (bool,),
    "string": (str,),
    "point": (str,),
    "colour": (str,),
}


def type_error(
    kind: ParamType, value: Any, points: Collection[str], colours: Collection[str]
) -> str | None:
    """Why ``value`` is not a valid ``kind``, or None when it is."""
    wanted = _PYTHON_TYPES[kind]
    if isinstance(value, bool) and bool not in wanted:
        return f"expected a {kind}, found the boolean {value!r}"
    if not isinstance(value, wanted):
        return f"expected a {kind}, found {type(value).__name__} {value!r}"
    if kind == "point" and value not in points:
        return f"unknown point '{value}'; {did_you_mean(value, points)}"
    if kind == "colour" and colours and value not in colours:
        return f"unknown colour '{value}'; {did_you_mean(value, colours)}"
    return None


def parse_override(kind: ParamType, text: str) -> Any:
    """A ``--set key=value`` string as a value of ``kind`` (numbers, booleans parsed)."""
    if kind in ("string", "point", "colour"):
        return text
    try:
        value = yaml.safe_load(text)
    except yaml.YAMLError:
        return text
    if kind == "number" and isinstance(value, int) and not isinstance(value, bool):
        return float(value)
    return value
