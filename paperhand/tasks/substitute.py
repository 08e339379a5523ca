"""``${name}`` substitution in loaded YAML, keeping source marks.

A string that is exactly ``${x}`` becomes the value of ``x`` with its type, and the value's own
mark (the call site) replaces the placeholder's, so an error in a macro argument points at the
argument, not at the macro body.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from paperhand.tasks.diagnostics import Diagnostic, Mark, did_you_mean
from paperhand.tasks.source import YMap, YSeq

PLACEHOLDER = re.compile(r"\$\{([A-Za-z_][A-Za-z0-9_]*)\}")


TEXT_KEYS = frozenset({"name", "doc", "description"})
"""Keys whose text may embed placeholders (``name: "fold ${bring}"``)."""


@dataclass(frozen=True)
class Bound:
    value: Any
    mark: Mark


@dataclass(frozen=True)
class Free:
    """A declared macro parameter without a value: a library's macro bodies are checked with
    these standing for their arguments."""

    name: str
    type: str

    def __str__(self) -> str:
        return f"${{{self.name}}}"

    @classmethod
    def unknown(cls, name: str) -> Free:
        """A value already reported as wrong: checked no further, so it is reported once."""
        return cls(name, "any")

    def stand_in(self) -> Any:
        """A value of the parameter's type, for the parts of validation that need one."""
        return {"number": 1.0, "integer": 1, "boolean": True}.get(self.type, str(self))


def new_map(like: YMap, items: dict[str, Any], value_marks: dict[str, Mark]) -> YMap:
    out = YMap(items)
    out.mark = like.mark
    out.key_marks = dict(like.key_marks)
    out.value_marks = value_marks
    return out


def new_seq(like: YSeq, items: list[Any], item_marks: list[Mark]) -> YSeq:
    out = YSeq(items)
    out.mark = like.mark
    out.item_marks = item_marks
    return out


def substitute(
    value: Any,
    bindings: Mapping[str, Bound],
    mark: Mark,
    report: Callable[[Diagnostic], None],
    skip: frozenset[str] = frozenset(),
    key: str = "",
) -> tuple[Any, Mark]:
    """``value`` with every placeholder replaced; returns the new value and its mark.

    Keys in ``skip`` (at the top level of a mapping) are left untouched. A placeholder must be
    the whole value, except in the text of :data:`TEXT_KEYS`.
    """
    if isinstance(value, YMap):
        items: dict[str, Any] = {}
        marks: dict[str, Mark] = {}
        for key, item in value.items():
            item_mark = value.value_marks.get(key, value.mark)
            if key in skip:
                items[key], marks[key] = item, item_mark
            else:
                items[key], marks[key] = substitute(item, bindings, item_mark, report, key=key)
        return new_map(value, items, marks), value.mark
    if isinstance(value, YSeq):
        pairs = [
            substitute(item, bindings, value.item_marks[i], report, key=key)
            for i, item in enumerate(value)
        ]
        return new_seq(value, [p[0] for p in pairs], [p[1] for p in pairs]), value.mark
    if isinstance(value, str) and "${" in value:
        whole = PLACEHOLDER.fullmatch(value)
        if whole:
            bound = _lookup(whole.group(1), bindings, mark, report)
            if bound is None:
                return Free.unknown(whole.group(1)), mark
            return (bound.value, mark if isinstance(bound.value, Free) else bound.mark)
        if key not in TEXT_KEYS:
            first = PLACEHOLDER.search(value)
            name = first.group(1) if first else "name"
            report(Diagnostic(
                mark, f"a placeholder must be the whole value, found {value!r}",
                expected=f'"${{{name}}}" alone, which keeps the parameter\'s type',
                hint=f"declare a parameter that holds the whole value and write \"${{{name}}}\"",
            ))
            return Free.unknown(name), mark

        def text(match: re.Match[str]) -> str:
            bound = _lookup(match.group(1), bindings, mark, report)
            return str(bound.value) if bound else match.group(0)

        return PLACEHOLDER.sub(text, value), mark
    return value, mark


def _lookup(
    name: str, bindings: Mapping[str, Bound], mark: Mark, report: Callable[[Diagnostic], None]
) -> Bound | None:
    if name in bindings:
        return bindings[name]
    report(Diagnostic(
        mark, f"unknown parameter '${{{name}}}'",
        expected=f"one of: {', '.join(sorted(bindings))}" if bindings else "no parameters here",
        hint=(hint if (hint := did_you_mean(name, bindings)).startswith("did you") else
              f"declare it under `params:`, e.g. {name}: {{type: number}}"),
    ))
    return None
