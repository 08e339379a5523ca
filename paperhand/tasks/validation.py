"""Validate one YAML mapping with a pydantic model and turn its errors into diagnostics."""

from __future__ import annotations

import difflib
import re
import typing
from collections.abc import Callable
from typing import Any, TypeVar

from pydantic import BaseModel, ValidationError

from paperhand.tasks.diagnostics import Diagnostic, Mark, did_you_mean
from paperhand.tasks.source import UNKNOWN_MARK, YMap, YSeq
from paperhand.tasks.source import mark_of as locate
from paperhand.tasks.strict import Loc, strict_problems
from paperhand.tasks.substitute import Free, new_map, new_seq
from paperhand.units import unit_of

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
        unit = unit_of(key)
        number = re.match(r"\s*[-+]?[0-9.]+(e[-+]?[0-9]+)?", value)
        suffix = f" (the key '{key}' already says the unit: {unit})" if unit else ""
        return f"write the number alone, e.g. {key}: {number.group(0).strip() if number else 1}{suffix}"
    return ""


def _plain(message: str) -> str:
    """pydantic's "Input should be greater than 0" as "expected a value greater than 0"."""
    message = re.sub(r"^Input should be (greater|less)", r"expected a value \1", message)
    return message.replace("Input should be ", "expected ", 1)


_BOUNDS = {"greater_than": "greater than", "greater_than_equal": "at least",
           "less_than": "less than", "less_than_equal": "at most"}
_BOUND_KEYS = {"greater_than": "gt", "greater_than_equal": "ge", "less_than": "lt",
               "less_than_equal": "le"}


def _bound_hint(loc: tuple[Any, ...], kind: str, item: Any) -> str:
    """The fix for a value out of range or not among the allowed ones."""
    ctx = item.get("ctx") or {}
    key = next((str(p) for p in reversed(loc) if isinstance(p, str)), "the value")
    if kind in _BOUNDS and _BOUND_KEYS[kind] in ctx:
        limit = ctx[_BOUND_KEYS[kind]]
        shown = f"{limit:g}" if isinstance(limit, float) else str(limit)
        return f"give {key} a value {_BOUNDS[kind]} {shown}"
    if kind == "literal_error" and "expected" in ctx:
        options = str(ctx["expected"])
        return f"write {key}: {options}" if " or " not in options else \
            f"write {key}: one of {options}"
    return ""


def _close(word: str, choices: list[str]) -> str:
    hint = did_you_mean(word, choices)
    return hint if hint.startswith("did you") else ""


def _slug(text: str) -> str:
    slug = re.sub(r"[^a-z0-9_-]+", "-", text.lower()).strip("-_")
    return slug or "my-task"


def _is_sequence_item(loc: tuple[Any, ...], kind: str) -> bool:
    return kind != "missing" or (bool(loc) and isinstance(loc[-1], int))


def _length_diagnostic(model: type[BaseModel], data: Any, loc: tuple[Any, ...], kind: str, item: Any, where: str,
                       mark_of: Callable[..., Mark]) -> Diagnostic:
    """``size_mm: [150]``: a list of the wrong length, said as such."""
    seq_loc = loc[:-1] if kind == "missing" else loc
    value: Any = data
    for part in seq_loc:
        value = value[part] if isinstance(value, dict | list) else None
    count = len(value) if isinstance(value, list | tuple) else 0
    ctx = item.get("ctx") or {}
    key = _path(seq_loc).rsplit(".", 1)[-1]
    if kind == "missing" or (kind == "too_long" and ctx.get("field_type") == "Tuple"):
        wanted = _tuple_length(model, loc) or ctx.get("max_length") or (int(loc[-1]) + 1)
        bound, hint = f"{wanted}", f"write {key}: [{', '.join(['...'] * int(wanted))}]"
    elif kind == "too_short":
        wanted = ctx.get("min_length", 1)
        bound, hint = f"at least {wanted}", f"give {key} at least {wanted} item(s)"
    else:
        wanted = ctx.get("max_length", 0)
        bound, hint = f"at most {wanted}", f"remove items from {key}"
    noun = "value" if wanted == 1 else "values"
    return Diagnostic(mark_of(data, seq_loc), f"{where}: {_path(seq_loc)}: expected {bound} "
                      f"{noun}, found {count}", found=_describe(value), hint=hint)


def _tuple_length(model: type[BaseModel], loc: tuple[Any, ...]) -> int:
    """How many items the fixed-length tuple field at ``loc[:-1]`` takes, or 0 if unknown."""
    owner = model if len(loc) == 2 else _nested_model(model, loc[:-2])
    field = owner.model_fields.get(str(loc[-2])) if owner else None
    args = typing.get_args(field.annotation) if field else ()
    return 0 if not args or args[-1] is Ellipsis else len(args)


def diagnostics_from(
    error: ValidationError, model: type[BaseModel], data: Any, where: str,
    fallback: Mark | None = None, items: list[Any] | None = None,
) -> list[Diagnostic]:
    """One diagnostic per pydantic error, located in ``data`` (a loaded YAML node).

    Parts of ``data`` that carry no position (values built by the language itself, such as
    the empty parameters of a bare condition name) are placed at ``fallback``.
    """

    def mark_of(node: Any, loc: tuple[Any, ...], key: bool = False) -> Mark:
        found = locate(node, loc, key=key)
        return fallback if fallback is not None and found == UNKNOWN_MARK else found

    found: list[Diagnostic] = []
    errors = list(error.errors(include_url=False) if items is None else items)
    misspelt = _misspelt_required(model, errors)
    for item in errors:
        loc = tuple(item["loc"])
        kind = item["type"]
        if kind == "missing" and loc in misspelt:
            continue  # reported once, as the misspelt key that meant it
        if kind == "extra_forbidden":
            key = str(loc[-1])
            owner = model if len(loc) == 1 else _nested_model(model, loc[:-1])
            keys = _keys(owner) if owner else []
            found.append(Diagnostic(
                mark_of(data, loc, key=True), f"unknown key '{key}' in {where}",
                expected=f"one of: {', '.join(keys)}" if keys else "",
                hint=_close(key, keys) or "remove it",
            ))
        elif kind in ("missing", "too_short", "too_long") and _is_sequence_item(loc, kind):
            found.append(_length_diagnostic(model, data, loc, kind, item, where, mark_of))
        elif kind == "string_pattern_mismatch" and loc == ("name",):
            found.append(Diagnostic(
                mark_of(data, loc), f"{where}: name {item.get('input')!r} is not a task name",
                expected="lower-case letters, digits, '-' and '_', starting with a letter or digit",
                hint=f"e.g. name: {_slug(str(item.get('input')))}",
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
            message = _plain(str(item["msg"]).removeprefix("Value error, "))
            path = _path(loc)
            found.append(Diagnostic(
                mark_of(data, loc), f"{where}: {path + ': ' if path else ''}{message}",
                found=_describe(item.get("input")) if loc else "",
                hint=_unit_hint(loc, item.get("input")) or _bound_hint(loc, kind, item),
            ))
    return found


def _misspelt_required(model: type[BaseModel], errors: list[Any]) -> set[tuple[Any, ...]]:
    """Locations of missing keys that an unknown key beside them most likely meant."""
    missing = {tuple(e["loc"]) for e in errors if e["type"] == "missing"}
    meant = set()
    for item in errors:
        loc = tuple(item["loc"])
        if item["type"] != "extra_forbidden":
            continue
        for close in difflib.get_close_matches(str(loc[-1]), [str(m[-1]) for m in missing
                                                              if m[:-1] == loc[:-1]], n=1):
            meant.add((*loc[:-1], close))
    return meant & missing


_VALUE_ERRORS = frozenset({
    "greater_than", "greater_than_equal", "less_than", "less_than_equal", "multiple_of",
    "finite_number", "literal_error", "enum", "string_pattern_mismatch", "string_too_short",
    "string_too_long", "unknown_point", "unknown_colour", "unmarked_point", "value_error",
})
"""Errors that depend on a value, not only on its type: not decided for a :class:`Free`."""


def _stand_ins(data: Any) -> tuple[Any, set[Loc]]:
    """``data`` with each :class:`Free` (at most two levels deep) replaced by a value of its
    type, and where they were."""
    free: set[Loc] = set()

    def swap(value: Any, loc: Loc) -> Any:
        if isinstance(value, Free):
            free.add(loc)
            return value.stand_in()
        if isinstance(value, YSeq) and len(loc) == 1:
            return new_seq(value, [swap(v, (*loc, i)) for i, v in enumerate(value)],
                           list(value.item_marks))
        if isinstance(value, list) and len(loc) == 1:
            return [swap(v, (*loc, i)) for i, v in enumerate(value)]
        return value

    items = {k: swap(v, (k,)) for k, v in data.items()}
    if not free:
        return data, free
    if isinstance(data, YMap):
        return new_map(data, items, dict(data.value_marks)), free
    return items, free


def _strict_diagnostic(data: Any, loc: Loc, expected: str, where: str, fallback: Mark | None,
                       unbound: Any = None) -> Diagnostic:
    """``unbound``: the data before :func:`_stand_ins`, when ``loc`` holds a :class:`Free`."""
    value: Any = unbound if unbound is not None else data
    for part in loc:
        value = value[part]
    found = locate(data, loc)
    if isinstance(value, Free):
        return Diagnostic(
            fallback if fallback is not None and found == UNKNOWN_MARK else found,
            f"{where}: {_path(loc)}: expected {expected}, found the {value.type} parameter "
            f"'{value}'", hint=f"pass a parameter of the right type, not '{value}'")
    boolean = "boolean" in expected
    hint = ""
    if boolean and isinstance(value, str) and value.lower() in ("yes", "no", "on", "off"):
        hint = f"write {'true' if value.lower() in ('yes', 'on') else 'false'}"
    elif boolean:
        hint = "write true or false"
    elif isinstance(value, str):
        number = re.fullmatch(r"\s*[-+]?[0-9.]+([eE][-+]?[0-9]+)?\s*", value)
        hint = _unit_hint(loc, value) or (f"write {value.strip()} without quotes" if number
                                          else f"write {expected}")
    else:
        hint = f"write {expected}"
    if isinstance(value, bool):
        kind, value = "the boolean", str(value).lower()
        shown = value
    else:
        kind = "the text" if isinstance(value, str) else type(value).__name__
        shown = _describe(value)
    return Diagnostic(
        fallback if fallback is not None and found == UNKNOWN_MARK else found,
        f"{where}: {_path(loc)}: expected {expected}, found {kind} {shown}", hint=hint,
    )


def _at(data: Any, loc: Loc) -> Any:
    for part in loc:
        data = data[part]
    return data


def validate(
    model: type[M], data: Any, where: str, report: Report, context: dict[str, Any] | None = None,
    mark: Mark | None = None,
) -> M | None:
    """``model`` validated from ``data``, or None after reporting every problem.

    Values are taken exactly as written (:mod:`paperhand.tasks.strict`); a :class:`Free`
    macro parameter is checked for its type only.
    """
    if not isinstance(data, dict):
        report(Diagnostic(
            mark or locate(data, ()), f"{where} must be a mapping",
            expected="key: value pairs", found=_describe(data),
        ))
        return None
    original = data
    data, free = _stand_ins(data)
    unchecked = {loc for loc in free if _at(original, loc).type == "any"}
    strict = [(loc, e) for loc, e in strict_problems(model, data) if loc not in unchecked]
    refused = {loc for loc, _ in strict}
    for loc, expected in strict:
        report(_strict_diagnostic(data, loc, expected, where, mark, original if loc in free
                                  else None))
    try:
        validated = model.model_validate(data, context=context)
    except ValidationError as error:
        kept = [item for item in error.errors(include_url=False)
                if tuple(item["loc"]) not in refused and not (strict and not item["loc"])
                and tuple(item["loc"]) not in unchecked
                and (tuple(item["loc"]) not in free or item["type"] not in _VALUE_ERRORS)]
        for diagnostic in diagnostics_from(error, model, data, where, mark, kept):
            report(diagnostic)
        return None
    return None if strict else validated
