"""A JSON Schema of the task language for editors (VS Code's YAML extension and others).

It is generated from the same pydantic models that validate task files, plus one entry per
registered primitive and condition, so completion offers exactly what ``validate`` accepts.
"""

from __future__ import annotations

from typing import Any

from paperhand.behaviours.registry import specs
from paperhand.tasks.schema import (
    NODE_FORMS,
    Decorations,
    LibraryModel,
    MacroModel,
    SheetModel,
    StackModel,
    TaskModel,
)

_NODE = {"$ref": "#/$defs/node"}
_NODES = {"type": "array", "items": _NODE}
_COND = {"$ref": "#/$defs/condition"}


def _inline(model: Any) -> dict[str, Any]:
    schema = model.model_json_schema(by_alias=True)
    schema.pop("title", None)
    return schema


def _decorations() -> dict[str, Any]:
    props = _inline(Decorations)["properties"]
    props["expect"] = {"anyOf": [_COND, {"type": "array", "items": _COND}],
                       "description": "condition(s) that must hold afterwards"}
    props["fallback"] = {"anyOf": [_NODE, _NODES], "description": "run if this node fails"}
    return props


def task_json_schema() -> dict[str, Any]:
    nodes = specs()
    decorations = _decorations()
    step_variants = []
    for name, spec in nodes.items():
        if spec.kind != "primitive":
            continue
        params = _inline(spec.params)
        step_variants.append({
            "type": "object",
            "description": spec.summary,
            "properties": {"do": {"const": name}, "with": params, **decorations},
            "required": ["do"],
            "additionalProperties": False,
        })
    macro_call = {"type": "object", "description": "a macro call",
                  "properties": {"do": {"type": "string"}, "with": {"type": "object"},
                                 **decorations}, "required": ["do"]}
    forms = []
    for key in NODE_FORMS:
        if key == "do":
            continue
        props = {**decorations}
        if key in ("sequence", "parallel", "repeat") or key == "fallback":
            props[key] = _NODES
        else:
            props[key] = _COND
        if key == "guard":
            props["steps"] = _NODES
        if key == "repeat":
            props.update(until=_COND, count={"type": "integer", "minimum": 1},
                         max_iterations={"type": "integer", "minimum": 1})
        if key == "parallel":
            props["policy"] = {"enum": ["all", "one"]}
        forms.append({"type": "object", "properties": props, "required": [key]})
    condition_variants: list[dict[str, Any]] = [{"type": "string", "enum": [
        n for n, s in nodes.items() if s.kind == "condition"]}]
    for name, spec in nodes.items():
        if spec.kind == "condition":
            condition_variants.append({"type": "object", "description": spec.summary,
                                       "properties": {name: {}}, "required": [name]})
    for combinator in ("all", "any"):
        condition_variants.append({"type": "object", "required": [combinator],
                                   "properties": {combinator: {"type": "array", "items": _COND}}})
    condition_variants.append({"type": "object", "required": ["not"],
                               "properties": {"not": _COND}})
    task = _inline(TaskModel)
    task["properties"].update(steps=_NODES, success={"type": "array", "items": _COND},
                              macros={"type": "object", "additionalProperties":
                                      {"$ref": "#/$defs/macro"}})
    macro = _inline(MacroModel)
    macro["properties"]["steps"] = _NODES
    library = _inline(LibraryModel)
    library["properties"]["macros"] = {"type": "object",
                                       "additionalProperties": {"$ref": "#/$defs/macro"}}
    defs = {**task.pop("$defs", {}), **macro.pop("$defs", {}), **library.pop("$defs", {})}
    defs.update(
        node={"anyOf": [*step_variants, macro_call, *forms]},
        condition={"anyOf": condition_variants},
        macro=macro,
        sheet=_inline(SheetModel),
        stack=_inline(StackModel),
        library=library,
    )
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": "paperhand/task@1",
        "title": "paperhand task or macro library",
        "anyOf": [task, {"$ref": "#/$defs/library"}],
        "$defs": defs,
    }
