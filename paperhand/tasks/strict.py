"""Exact scalar types for parameter values.

pydantic's lax mode would read ``yes``, ``1`` or ``"13"`` as a boolean or a number. The task
language accepts only ``true``/``false`` for a boolean and only numbers for numbers, for
primitive parameters exactly as for macro parameters (:mod:`paperhand.tasks.typed_values`).
"""

from __future__ import annotations

import types
import typing
from typing import Any

from pydantic import BaseModel

Loc = tuple[str | int, ...]

_EXPECTED = {bool: "a boolean (true or false)", int: "an integer", float: "a number"}


def strict_problems(model: type[BaseModel], data: dict[str, Any]) -> list[tuple[Loc, str]]:
    """``(loc, expected)`` for every value that pydantic would coerce instead of refusing."""
    found: list[tuple[Loc, str]] = []
    for name, field in model.model_fields.items():
        key = field.alias or name
        if key in data:
            _walk(field.annotation, data[key], (key,), found)
    return found


def _walk(annotation: Any, value: Any, loc: Loc, found: list[tuple[Loc, str]]) -> None:
    origin = typing.get_origin(annotation)
    args = typing.get_args(annotation)
    if origin is typing.Annotated:
        _walk(args[0], value, loc, found)
    elif origin in (typing.Union, types.UnionType):
        if value is None and type(None) in args:
            return
        arms = [a for a in args if a is not type(None)]
        trials = []
        for arm in arms:
            trial: list[tuple[Loc, str]] = []
            _walk(arm, value, loc, trial)
            if not trial:
                return
            trials.append(trial)
        found.extend(trials[0])
    elif origin in (tuple, list) and isinstance(value, list | tuple):
        for index, item in enumerate(value):
            if origin is tuple and not (len(args) == 2 and args[1] is Ellipsis):
                if index >= len(args):
                    return
                item_type = args[index]
            else:
                item_type = args[0] if args else Any
            _walk(item_type, item, (*loc, index), found)
    elif annotation in _EXPECTED and not _exact(annotation, value):
        found.append((loc, _EXPECTED[annotation]))


def _exact(kind: type, value: Any) -> bool:
    if kind is bool:
        return isinstance(value, bool)
    if isinstance(value, bool):
        return False
    return isinstance(value, int) if kind is int else isinstance(value, int | float)
