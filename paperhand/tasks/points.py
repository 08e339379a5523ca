"""Named points of a sheet: literal coordinates and points derived from other points."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from paperhand.tasks.diagnostics import Diagnostic, Mark, did_you_mean

Report = Callable[[Diagnostic], None]
Locate = Callable[[str], Mark]

_FORMS = "[x, y] in mm, {midpoint: [P, Q]} or {between: [P, Q], t: 0.25}"


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def resolve_points(
    definitions: dict[str, Any], locate: Locate, report: Report
) -> dict[str, tuple[float, float]]:
    """Coordinates (mm) of every point; unknown references and cycles are reported."""
    resolved: dict[str, tuple[float, float]] = {}
    visiting: list[str] = []

    def resolve(name: str) -> tuple[float, float] | None:
        if name in resolved:
            return resolved[name]
        if name in visiting:
            cycle = " → ".join([*visiting[visiting.index(name) :], name])
            report(Diagnostic(locate(name), f"points defined in a cycle: {cycle}",
                              hint="define one of them with coordinates [x, y]"))
            return None
        visiting.append(name)
        try:
            value = _point_value(name, definitions[name], locate, report, resolve_ref)
        finally:
            visiting.pop()
        if value is not None:
            resolved[name] = value
        return value

    def resolve_ref(owner: str, ref: Any) -> tuple[float, float] | None:
        if not isinstance(ref, str) or ref not in definitions:
            report(Diagnostic(locate(owner), f"point '{owner}' refers to unknown point {ref!r}",
                              expected="a point defined under points/corners",
                              hint=did_you_mean(str(ref), definitions)))
            return None
        return resolve(ref)

    for name in definitions:
        resolve(name)
    return resolved


def _point_value(
    name: str,
    value: Any,
    locate: Locate,
    report: Report,
    resolve_ref: Callable[[str, Any], tuple[float, float] | None],
) -> tuple[float, float] | None:
    if isinstance(value, list):
        if len(value) == 2 and all(_is_number(v) for v in value):
            return float(value[0]), float(value[1])
    elif isinstance(value, dict):
        keys = set(value)
        if keys in ({"midpoint"}, {"between", "t"}):
            pair = value.get("midpoint", value.get("between"))
            t = value.get("t", 0.5)
            if isinstance(pair, list) and len(pair) == 2 and _is_number(t):
                p, q = resolve_ref(name, pair[0]), resolve_ref(name, pair[1])
                if p is None or q is None:
                    return None
                return p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])
    report(Diagnostic(locate(name), f"point '{name}' is not a point definition",
                      expected=_FORMS, found=repr(value), hint=f"e.g. {name}: [0, 0]"))
    return None


def check_inside(
    points: dict[str, tuple[float, float]], size_mm: tuple[float, float], locate: Locate,
    report: Report,
) -> None:
    """Points must lie on the sheet (with 0.01 mm of slack for rounding)."""
    w, h = size_mm
    for name, (x, y) in points.items():
        if not (-0.01 <= x <= w + 0.01 and -0.01 <= y <= h + 0.01):
            report(Diagnostic(locate(name), f"point '{name}' at ({x:g}, {y:g}) mm is off the sheet",
                              expected=f"0 ≤ x ≤ {w:g} and 0 ≤ y ≤ {h:g} (size_mm)",
                              found=f"({x:g}, {y:g})",
                              hint="move the point onto the sheet, or enlarge size_mm"))
