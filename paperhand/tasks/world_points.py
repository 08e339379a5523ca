"""World parameters that name points of the sheet (``fold: [C, A]`` of origami-table).

Which parameters name points is read from the world's parameter model as data: its JSON Schema
marks them with :data:`~paperhand.params.POINT_KIND` (what :data:`~paperhand.params.PointName`
writes). Values the task writes and defaults it leaves alike must name points of its sheet, so
that a world never looks up a point that does not exist at the end of a run.
"""

from __future__ import annotations

from collections.abc import Callable, Collection, Iterator
from typing import Any

from paperhand.params import Params, names_points
from paperhand.tasks.diagnostics import Diagnostic, Mark, did_you_mean

Report = Callable[[Diagnostic], None]


def point_fields(model: type[Params]) -> Iterator[tuple[str, Any]]:
    """``(key, default)`` of each parameter of ``model`` that names points."""
    schema = model.model_json_schema(by_alias=True)
    for key, prop in schema.get("properties", {}).items():
        if names_points(prop):
            yield key, prop.get("default")


def check_world_points(
    model: type[Params], given: Any, points: Collection[str], world: str, where: Mark,
    report: Report,
) -> None:
    """Report each point named by a world parameter (given, or its default) that the sheet
    lacks; positions are the value's own, or ``where`` for a default."""
    values = given if isinstance(given, dict) else {}
    for key, default in point_fields(model):
        if key in values:
            for name, mark in _named(values[key], _mark(values, key, where)):
                if isinstance(name, str) and name not in points:
                    report(Diagnostic(
                        mark, f"parameter '{key}' of world '{world}' names unknown point "
                        f"'{name}'", expected=f"a point of the sheet: {', '.join(sorted(points))}",
                        hint=_fix(name, points)))
        else:
            missing = [n for n, _ in _named(default, where)
                       if isinstance(n, str) and n not in points]
            if missing:
                shown = default if isinstance(default, str) else ", ".join(map(str, default))
                report(Diagnostic(
                    where, f"world '{world}': parameter '{key}' defaults to [{shown}], but the "
                    f"sheet has no point{'s' if len(missing) > 1 else ''} "
                    f"{' or '.join(repr(m) for m in missing)}",
                    hint=f"set it: `with: {{{key}: [...]}}` with points of the sheet"))


def _fix(name: str, points: Collection[str]) -> str:
    close = did_you_mean(name, points)
    return close if close.startswith("did you") else f"define {name} under sheet.points"


def _mark(values: Any, key: str, where: Mark) -> Mark:
    return getattr(values, "value_marks", {}).get(key, where)


def _named(value: Any, mark: Mark) -> Iterator[tuple[Any, Mark]]:
    if isinstance(value, list | tuple):
        marks = getattr(value, "item_marks", [mark] * len(value))
        yield from zip(value, marks, strict=False)
    elif value is not None:
        yield value, mark
