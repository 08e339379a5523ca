"""Conditions in task files: ``NAME``, ``{NAME: {params}}``, ``{NAME: VALUE, more: ...}``,
and the combinators ``not``, ``all``, ``any``."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from paperhand.behaviours.registry import NodeSpec
from paperhand.tasks.catalog import Catalog
from paperhand.tasks.diagnostics import Diagnostic, Mark, did_you_mean
from paperhand.tasks.graph import ConditionIR
from paperhand.tasks.substitute import new_map
from paperhand.tasks.validation import validate

Report = Callable[[Diagnostic], None]
COMBINATORS = ("not", "all", "any")
_EXPECTED = "a condition: NAME, {NAME: {params}}, {NAME: VALUE, ...}, {not|all|any: ...}"


class ConditionParser:
    def __init__(self, catalog: Catalog, robot: str, context: dict[str, Any], report: Report):
        self.catalog = catalog
        self.robot = robot
        self.context = context
        self.report = report

    @property
    def names(self) -> list[str]:
        return [n for n, s in self.catalog.nodes.items() if s.kind == "condition"]

    def parse(self, raw: Any, mark: Mark) -> ConditionIR | None:
        if isinstance(raw, str):
            return self._leaf(raw, {}, mark, mark)
        if not isinstance(raw, dict) or not raw:
            self.report(Diagnostic(mark, "expected a condition", expected=_EXPECTED,
                                   found=repr(raw), hint="name a condition; `paperhand "
                                   "primitives` lists them with their parameters"))
            return None
        mark = getattr(raw, "mark", mark)
        combinator = [k for k in raw if k in COMBINATORS]
        if combinator:
            return self._combine(raw, combinator[0], mark)
        named = [k for k in raw if k in self.catalog.nodes]
        if len(named) != 1:
            keys = ", ".join(map(str, raw))
            guess = next(iter(raw))
            self.report(Diagnostic(
                mark, f"cannot tell which condition this is (keys: {keys})", expected=_EXPECTED,
                hint=did_you_mean(str(guess), [*self.names, *COMBINATORS]) if not named
                else "name exactly one condition per mapping; combine with all: [...]",
            ))
            return None
        name = named[0]
        value = raw[name]
        rest = {k: v for k, v in raw.items() if k != name}
        spec = self.catalog.nodes[name]
        if isinstance(value, dict) and not rest:
            params: Any = value
        elif value is None or (isinstance(value, dict) and not value):
            params = rest
        elif spec.primary is None:
            self.report(Diagnostic(
                raw.value_marks.get(name, mark), f"condition '{name}' takes its parameters as a mapping",
                expected=f"{{{name}: {{...}}}}", found=repr(value),
                hint=f"its parameters: {', '.join(spec.params.model_fields)}",
            ))
            return None
        else:
            params = {spec.primary: value, **rest}
            if hasattr(raw, "value_marks"):
                params = _with_marks(raw, params, {spec.primary: name})
        return self._leaf(name, params, mark, raw.key_marks.get(name, mark))

    def _combine(self, raw: Any, kind: str, mark: Mark) -> ConditionIR | None:
        if len(raw) != 1:
            self.report(Diagnostic(mark, f"'{kind}' must be alone in its mapping",
                                   hint=f"write {{{kind}: ...}} as its own condition"))
            return None
        value = raw[kind]
        value_mark = raw.value_marks.get(kind, mark)
        if kind == "not":
            child = self.parse(value, value_mark)
            return ConditionIR("not", f"not {child.name}", mark, children=(child,)) if child else None
        if not isinstance(value, list) or not value:
            self.report(Diagnostic(value_mark, f"'{kind}' takes a list of conditions",
                                   found=repr(value), hint=f"{kind}: [COND, COND]"))
            return None
        marks = getattr(value, "item_marks", [value_mark] * len(value))
        children = [self.parse(item, marks[i]) for i, item in enumerate(value)]
        if any(c is None for c in children):
            return None
        kids = tuple(c for c in children if c is not None)
        joiner = " and " if kind == "all" else " or "
        return ConditionIR(kind, "(" + joiner.join(c.name for c in kids) + ")", mark, children=kids)

    def _leaf(self, name: str, params: Any, mark: Mark, name_mark: Mark) -> ConditionIR | None:
        spec = self.catalog.nodes.get(name)
        if spec is None:
            self.report(Diagnostic(name_mark, f"unknown condition '{name}'", expected=_EXPECTED,
                                   hint=did_you_mean(name, self.names)))
            return None
        if spec.kind != "condition":
            self.report(Diagnostic(name_mark, f"'{name}' is a primitive, not a condition",
                                   hint=f"run it as a step: `- do: {name}`"))
            return None
        if not runs_on(spec, self.robot, name_mark, self.report):
            return None
        validated = validate(spec.params, params, f"condition '{name}'", self.report,
                             self.context, mark=mark)
        if validated is None:
            return None
        return ConditionIR("leaf", spec.display_name(validated), mark, spec, validated)


def runs_on(spec: NodeSpec, robot: str, mark: Mark, report: Report) -> bool:
    """Whether ``spec`` runs on ``robot``; reports the mismatch when it does not.

    An empty ``robot`` (a library, or a task whose robot is missing) runs anything."""
    if not robot or not spec.robots or robot in spec.robots:
        return True
    report(Diagnostic(mark, f"{spec.kind} '{spec.name}' runs on {', '.join(spec.robots)}, "
                      f"not on this task's robot '{robot}'",
                      hint="change `robot:` or use one of this robot's behaviours"))
    return False


def _with_marks(raw: Any, params: dict[str, Any], renamed: dict[str, str]) -> Any:
    """A copy of ``params`` as a YMap whose marks come from ``raw`` (for error positions)."""
    marks = {k: raw.value_marks.get(renamed.get(k, k), raw.mark) for k in params}
    out = new_map(raw, params, marks)
    out.key_marks = {k: raw.key_marks.get(renamed.get(k, k), raw.mark) for k in params}
    return out
