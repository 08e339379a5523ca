"""Validate one YAML mapping with a pydantic model and turn its errors into diagnostics."""

from __future__ import annotations

import re
from collections.abc import Callable
from typing import Any, TypeVar

from pydantic import BaseModel, ValidationError

from paperhand.tasks.diagnostics import Diagnostic, Mark, did_you_mean
from paperhand.tasks.source import UNKNOWN_MARK
from paperhand.tasks.source import mark_of as locate

M = TypeVar("M", bound=BaseModel)
Report = Callable[[Diagnostic], None]


def _keys(model: type[BaseModel]) -> list[str]:
    return [f.alias or name for name, f in model.model_fields.items()]


def _nested_model(model: type[BaseModel], loc: tuple[Any, ...]) -> type[BaseModel] | None:
    """The model that owns the last element of ``loc``, when the path runs through models."""
    current: Any = model
    for part in loc:
        if not (isinstance(current, type) and issubclass(current, BaseModel)):
            return None
        field = next(
            (f for n, f in current.model_fields.items() if part in (n, f.alias)), None
        )
        if field is None:
            return None
        annotation = field.annotation
        candidates = [annotation, *getattr(annotation, "__args__", ())]
        current = next(
            (c for c in candidates if isinstance(c, type) and issubclass(c, BaseModel)), None
        )
    return current if isinstance(current, type) and issubclass(current, BaseModel) else None


def _describe(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def _path(loc: tuple[Any, ...]) -> str:
    return ".".join(str(p) for p in loc if not (isinstance(p, str) and p[:1].isupper()))


_WITH_UNIT = re.compile(r"^\s*[-+]?[0-9.]+(e[-+]?[0-9]+)?\s*[a-zA-Zµ°/]+\s*$")


def _unit_hint(loc: tuple[Any, ...], value: Any) -> str:
    """A fix for ``timeout_s: 3 s``: the unit belongs in the key, the value is a number."""
    key = next((p for p in reversed(loc) if isinstance(p, str)), "")
    if isinstance(value, str) and _WITH_UNIT.match(value):
        unit = key.rsplit("_", 1)[-1] if "_" in key else ""
        number = re.match(r"\s*[-+]?[0-9.]+(e[-+]?[0-9]+)?", value)
        suffix = f" (the key '{key}' already says the unit: {unit})" if unit else ""
        return f"write the number alone, e.g. {key}: {number.group(0).strip() if number else 1}{suffix}"
    return ""


def diagnostics_from(
    error: ValidationError, model: type[BaseModel], data: Any, where: str,
    fallback: Mark | None = None,
) -> list[Diagnostic]:
    """One diagnostic per pydantic error, located in ``data`` (a loaded YAML node).

    Parts of ``data`` that carry no position (values built by the language itself, such as
    the empty parameters of a bare condition name) are placed at ``fallback``.
    """

    def mark_of(node: Any, loc: tuple[Any, ...], key: bool = False) -> Mark:
        found = locate(node, loc, key=key)
        return fallback if fallback is not None and found == UNKNOWN_MARK else found

    found: list[Diagnostic] = []
    for item in error.errors(include_url=False):
        loc = tuple(item["loc"])
        kind = item["type"]
        if kind == "extra_forbidden":
            key = str(loc[-1])
            owner = model if len(loc) == 1 else _nested_model(model, loc[:-1])
            keys = _keys(owner) if owner else []
            found.append(Diagnostic(
                mark_of(data, loc, key=True), f"unknown key '{key}' in {where}",
                expected=f"one of: {', '.join(keys)}" if keys else "",
                hint=did_you_mean(key, keys) if keys else "remove it",
            ))
        elif kind == "missing":
            key = str(loc[-1])
            owner = model if len(loc) == 1 else _nested_model(model, loc[:-1])
            field = owner.model_fields.get(key) if owner else None
            description = field.description if field and field.description else ""
            found.append(Diagnostic(
                mark_of(data, loc[:-1]), f"missing required key '{key}' in {where}",
                expected=f"{key}: {description}" if description else f"a value for '{key}'",
                hint=f"add `{key}: ...`",
            ))
        else:
            message = str(item["msg"]).removeprefix("Value error, ")
            path = _path(loc)
            found.append(Diagnostic(
                mark_of(data, loc), f"{where}: {path + ': ' if path else ''}{message}",
                found=_describe(item.get("input")) if loc else "",
                hint=_unit_hint(loc, item.get("input")),
            ))
    return found


def validate(
    model: type[M], data: Any, where: str, report: Report, context: dict[str, Any] | None = None,
    mark: Mark | None = None,
) -> M | None:
    """``model`` validated from ``data``, or None after reporting every problem."""
    if not isinstance(data, dict):
        report(Diagnostic(
            mark or locate(data, ()), f"{where} must be a mapping",
            expected="key: value pairs", found=_describe(data),
        ))
        return None
    try:
        return model.model_validate(data, context=context)
    except ValidationError as error:
        for diagnostic in diagnostics_from(error, model, data, where, mark):
            report(diagnostic)
        return None
