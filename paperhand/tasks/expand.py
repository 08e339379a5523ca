"""Expansion of task-graph nodes: validate each node, call macros, produce :class:`NodeIR`.

Macro calls are expanded in place: the call becomes a sequence named after the macro and its
arguments (``valley_fold[C→A]``), whose primitives are named ``valley_fold[C→A] / turning_up``.
Recursion is an error that shows the cycle.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Collection
from dataclasses import dataclass, replace
from typing import Any

from paperhand.tasks.catalog import Catalog
from paperhand.tasks.conditions import ConditionParser, runs_on
from paperhand.tasks.diagnostics import Diagnostic, Mark, did_you_mean
from paperhand.tasks.graph import ConditionIR, NodeIR
from paperhand.tasks.schema import (
    NODE_FORMS,
    DoNode,
    MacroModel,
    ParallelNode,
    SelectorNode,
)
from paperhand.tasks.substitute import Bound, Free, new_map, substitute
from paperhand.tasks.typed_values import a, type_error
from paperhand.tasks.validation import validate

Report = Callable[[Diagnostic], None]
_FORM_LIST = ", ".join(NODE_FORMS)
_DECORATIONS = ("name", "expect", "retry", "timeout_s", "fallback")
_CALLED = re.compile(r"^(parameters of|condition) '[^']+': ")


@dataclass(frozen=True)
class Macro:
    name: str
    model: MacroModel
    raw: Any
    mark: Mark


@dataclass(frozen=True)
class Scope:
    stack: tuple[str, ...] = ()
    prefix: str = ""

    def named(self, name: str) -> str:
        return f"{self.prefix} / {name}" if self.prefix else name


class NodeExpander:
    def __init__(
        self, catalog: Catalog, robot: str, macros: dict[str, Macro],
        points: Collection[str] | None, context: dict[str, Any], report: Report,
    ):
        self.catalog = catalog
        self.robot = robot
        self.macros = macros
        self.points = points
        self.context = context
        self.report = report
        self.includes_failed = False
        self.conditions = ConditionParser(catalog, robot, context, lambda d: self.report(d))

    def nodes(self, raw: Any, mark: Mark, scope: Scope, *, single_ok: bool = False) -> list[NodeIR]:
        if single_ok and isinstance(raw, dict):
            raw_items, marks = [raw], [getattr(raw, "mark", mark)]
        elif isinstance(raw, list):
            raw_items, marks = list(raw), list(getattr(raw, "item_marks", [mark] * len(raw)))
        else:
            self.report(Diagnostic(mark, "expected a list of nodes", found=repr(raw),
                                   hint="write each node as a `- do: ...` item"))
            return []
        out = [self.node(item, marks[i], scope) for i, item in enumerate(raw_items)]
        return [n for n in out if n is not None]

    def node(self, raw: Any, mark: Mark, scope: Scope) -> NodeIR | None:
        if not isinstance(raw, dict):
            hint = f"write `- do: {raw}`" if isinstance(raw, str) else ""
            self.report(Diagnostic(mark, "expected a node", expected=f"a mapping with one of: "
                                   f"{_FORM_LIST}", found=repr(raw), hint=hint))
            return None
        mark = raw.mark
        form = next((k for k in NODE_FORMS if k in raw), None)
        if form is None:
            keys = [str(k) for k in raw]
            self.report(Diagnostic(
                mark, f"cannot tell what kind of node this is (keys: {', '.join(keys)})",
                expected=f"one of the keys: {_FORM_LIST}",
                hint=did_you_mean(keys[0], NODE_FORMS) if keys else "",
            ))
            return None
        model = validate(NODE_FORMS[form], raw, f"'{form}' node", self.report, mark=mark)
        value_mark = raw.value_marks.get(form, mark)
        if model is None:
            self._check_core(form, raw, value_mark, scope)
            return None
        built = self._build(form, model, raw, value_mark, scope)
        if built is None:
            return None
        return self._decorate(built, model, raw, scope)

    def _check_core(self, form: str, raw: Any, mark: Mark, scope: Scope) -> None:
        """After a node's own keys failed, still check what it runs, to report all at once."""
        core = new_map(raw, {k: v for k, v in raw.items() if k not in _DECORATIONS},
                       dict(raw.value_marks))
        model = validate(NODE_FORMS[form], core, "", lambda diagnostic: None)
        if model is not None:
            self._build(form, model, core, mark, scope)

    def _build(self, form: str, model: Any, raw: Any, mark: Mark, scope: Scope) -> NodeIR | None:
        if form == "do":
            return self._do(model, raw, scope)
        if form == "check":
            cond = self.conditions.parse(raw["check"], mark)
            return NodeIR("check", cond.name, raw.mark, condition=cond) if cond else None
        if form == "guard":
            cond = self.conditions.parse(raw["guard"], mark)
            body = self.nodes(raw["steps"], raw.value_marks.get("steps", raw.mark), scope)
            if cond is None or not body:
                return None
            return NodeIR("guard", f"while {cond.name}", raw.mark, body, condition=cond)
        if form == "repeat":
            body = self.nodes(raw["repeat"], mark, scope)
            cond = None
            if model.until is not None:
                cond = self.conditions.parse(raw["until"], raw.value_marks.get("until", raw.mark))
                if cond is None:
                    return None
            label = f"until {cond.name}" if cond else f"×{model.count}"
            return NodeIR("repeat", f"repeat {label}", raw.mark, body, condition=cond,
                          count=model.count, max_iterations=model.max_iterations)
        children = self.nodes(raw[form], mark, scope)
        if form == "parallel":
            assert isinstance(model, ParallelNode)
            return NodeIR("parallel", f"parallel ({model.policy})", raw.mark, children,
                          policy=model.policy)
        kind = "selector" if isinstance(model, SelectorNode) else "sequence"
        return NodeIR(kind, "fallback" if kind == "selector" else "sequence", raw.mark, children)

    def _do(self, model: DoNode, raw: Any, scope: Scope) -> NodeIR | None:
        name = model.do
        name_mark = raw.value_marks.get("do", raw.mark)
        args = raw.get("with", {})
        args_mark = raw.value_marks.get("with", raw.mark)
        if name in self.macros:
            return self._call(self.macros[name], args, args_mark, name_mark, scope)
        spec = self.catalog.nodes.get(name)
        if spec is None:
            if self.includes_failed:
                return None  # the macro may be in the include that could not be read
            choices = [*self.macros, *(n for n, s in self.catalog.nodes.items()
                                        if s.kind == "primitive")]
            self.report(Diagnostic(name_mark, f"unknown primitive or macro '{name}'",
                                   expected="a primitive (`paperhand primitives`) or a macro",
                                   hint=did_you_mean(name, choices)))
            return None
        if spec.kind == "condition":
            self.report(Diagnostic(name_mark, f"'{name}' is a condition, not a primitive",
                                   hint=f"check it with `- check: {name}` or use it in expect:"))
            return None
        if not runs_on(spec, self.robot, name_mark, self.report):
            return None
        if self.robot and not spec.implemented:
            self.report(Diagnostic(
                name_mark, f"primitive '{name}' is not implemented on robot '{self.robot}' yet",
                expected="primitives that `paperhand primitives` lists as implemented",
                hint="remove the step, or replace it by implemented primitives"))
            return None
        params = validate(spec.params, args, f"parameters of '{name}'", self.report,
                          self.context, mark=args_mark)
        if params is None:
            return None
        display = spec.display_name(params)
        if scope.prefix.endswith(display.removeprefix(spec.name)):
            display = spec.name  # valley_fold[C→A] / turning_up, not ... / turning_up[C→A]
        return NodeIR("step", scope.named(display), raw.mark, spec=spec, params=params)

    def _call(
        self, macro: Macro, args: Any, args_mark: Mark, name_mark: Mark, scope: Scope
    ) -> NodeIR | None:
        if macro.name in scope.stack:
            cycle = " → ".join([*scope.stack[scope.stack.index(macro.name):], macro.name])
            self.report(Diagnostic(name_mark, f"macro recursion: {cycle}",
                                   hint="a macro may not call itself, directly or through others"))
            return None
        bindings = self._bind(macro, args, args_mark)
        if bindings is None:
            return None
        body, _ = substitute(macro.raw["steps"], bindings,
                             macro.raw.value_marks.get("steps", macro.mark), self.report)
        points = [str(b.value) for n, b in bindings.items()
                  if macro.model.params[n].type == "point"]
        label = "→".join(points) if points else ",".join(
            str(bindings[n].value) for n in list(macro.model.params)[:2])
        title = f"{macro.name}[{label}]" if label else macro.name
        outer = self.report
        seen: set[str] = set()

        def from_call(diagnostic: Diagnostic) -> None:
            """A problem in another file's macro body is the call's: show it at the call,
            with the body's line as context, once per call."""
            if diagnostic.mark.file == name_mark.file:
                where = f"in macro '{macro.name}' called at {name_mark}"
                outer(replace(diagnostic, hint=f"{diagnostic.hint}; {where}" if diagnostic.hint
                              else where))
                return
            cause = _CALLED.sub("", diagnostic.message)
            if cause in seen:
                return
            seen.add(cause)
            where = f"raised in macro '{macro.name}' at {diagnostic.mark}"
            outer(replace(diagnostic, mark=name_mark,
                          hint=f"{diagnostic.hint}; {where}" if diagnostic.hint else where))

        self.report = from_call
        try:
            children = self.nodes(body, macro.mark, Scope((*scope.stack, macro.name), title))
        finally:
            self.report = outer
        if not children:
            return None
        return NodeIR("sequence", scope.named(title) if scope.prefix else title, name_mark, children)

    def check_macro(self, macro: Macro) -> None:
        """Check a macro's body on its own, each parameter standing for any value of its type
        (its default where it has one): how a library is validated without a task."""
        bindings = {name: Bound(decl.default if decl.default is not None else
                                Free(name, decl.type), macro.mark)
                    for name, decl in macro.model.params.items()}
        body, _ = substitute(macro.raw["steps"], bindings,
                             macro.raw.value_marks.get("steps", macro.mark), self.report)
        self.nodes(body, macro.mark, Scope((macro.name,), macro.name))

    def _bind(self, macro: Macro, args: Any, mark: Mark) -> dict[str, Bound] | None:
        ok = True
        declared = macro.model.params
        marks = getattr(args, "value_marks", {})
        key_marks = getattr(args, "key_marks", {})
        misspelt: set[str] = set()
        for key in args:
            if key not in declared:
                ok = False
                hint = did_you_mean(key, [n for n in declared if n not in args])
                if hint.startswith("did you"):
                    misspelt.add(hint.split("'")[1])
                self.report(Diagnostic(
                    key_marks.get(key, mark), f"macro '{macro.name}' has no parameter '{key}'",
                    expected=f"one of: {', '.join(declared)}" if declared else "no parameters",
                    hint=hint if hint.startswith("did you") else "remove it"))
        bindings: dict[str, Bound] = {}
        for name, decl in declared.items():
            if name in args:
                value, where = args[name], marks.get(name, mark)
            elif decl.default is not None:
                value, where = decl.default, macro.mark
            elif name in misspelt:
                ok = False  # reported as the misspelt key
                continue
            else:
                ok = False
                self.report(Diagnostic(mark, f"macro '{macro.name}' needs parameter '{name}'",
                                       expected=f"{name}: a {decl.type}" +
                                       (f" ({decl.doc})" if decl.doc else ""),
                                       hint=f"add `{name}: ...` under `with:`"))
                continue
            problem = type_error(decl.type, value, self.points, self.catalog.colours)
            if problem:
                ok = False
                fix = "" if "did you mean" in problem else f"give {name} {a(decl.type)}"
                self.report(Diagnostic(where, f"argument '{name}' of macro '{macro.name}': "
                                       f"{problem}", hint=fix))
                continue
            bindings[name] = Bound(value, where)
        return bindings if ok else None

    def _decorate(self, node: NodeIR, model: Any, raw: Any, scope: Scope) -> NodeIR:
        if model.name:
            node.name = model.name
        if model.expect is not None:
            where = raw.value_marks.get("expect", raw.mark)
            expect = raw["expect"]
            items = expect if isinstance(expect, list) else [expect]
            marks = getattr(expect, "item_marks", [where] * len(items))
            node.expect = [c for i, item in enumerate(items)
                           if (c := self.conditions.parse(item, marks[i])) is not None]
        node.retry = model.retry
        node.timeout_s = model.timeout_s
        if raw.get("fallback") is not None and not isinstance(model, SelectorNode):
            node.fallback = self.nodes(raw["fallback"], raw.value_marks.get("fallback", raw.mark),
                                       scope, single_ok=True)
        return node

    def conditions_list(self, raw: Any, mark: Mark) -> list[ConditionIR]:
        if not isinstance(raw, list):
            self.report(Diagnostic(mark, "expected a list of conditions", found=repr(raw)))
            return []
        marks = getattr(raw, "item_marks", [mark] * len(raw))
        return [c for i, item in enumerate(raw) if (c := self.conditions.parse(item, marks[i]))]
