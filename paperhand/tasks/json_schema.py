"""A JSON Schema of the task language for editors (VS Code's YAML extension and others).

It is generated from the same pydantic models that validate task files, plus one entry per
registered primitive and condition, world and shipped macro, so completion offers what
``validate`` accepts. Wherever a typed value may stand, so may a ``"${name}"`` placeholder.
What needs the whole task (points of the sheet, macros of included files) is left to
``paperhand validate``.
"""

from __future__ import annotations

from typing import Any

from paperhand.behaviours.registry import specs
from paperhand.tasks.catalog import Catalog
from paperhand.tasks.schema import (
    NODE_FORMS,
    Decorations,
    LibraryModel,
    MacroModel,
    SheetModel,
    StackModel,
    TaskModel,
)
from paperhand.tasks.shipped_macros import shipped_macros

_NODE = {"$ref": "#/$defs/node"}
_NODES = {"type": "array", "items": _NODE, "minItems": 1}
_COND = {"$ref": "#/$defs/condition"}
PLACEHOLDER = {"type": "string", "pattern": r"^\$\{[A-Za-z_][A-Za-z0-9_]*\}$",
               "description": "a parameter of the task or macro: \"${name}\""}
_TYPED = ("number", "integer", "boolean", "array", "object", "null")
_ANNOTATIONS = ("description", "default", "title", "examples")
_PARAM_TYPES = {"point": {"type": "string"}, "string": {"type": "string"},
                "colour": {"type": "string"}, "number": {"type": "number"},
                "integer": {"type": "integer"}, "boolean": {"type": "boolean"}}


def with_placeholders(schema: Any) -> Any:
    """``schema`` where every non-text value may also be a ``"${name}"`` placeholder."""
    if isinstance(schema, list):
        return [with_placeholders(s) for s in schema]
    if not isinstance(schema, dict):
        return schema
    out = {k: _children(k, v) for k, v in schema.items()}
    if "anyOf" in out:
        if PLACEHOLDER not in out["anyOf"]:
            out["anyOf"] = [*out["anyOf"], PLACEHOLDER]
        return out
    typed = out.get("type") in _TYPED or "enum" in out or "const" in out
    if not typed or "$ref" in out:
        return out
    notes = {k: out.pop(k) for k in _ANNOTATIONS if k in out}
    return {**notes, "anyOf": [out, PLACEHOLDER]}


def _inside(schema: dict[str, Any]) -> dict[str, Any]:
    """Placeholders accepted for the values inside an object, not for the object itself."""
    return {k: _children(k, v) for k, v in schema.items()}


def _children(key: str, value: Any) -> Any:
    if key in ("properties", "$defs", "patternProperties"):
        return {k: with_placeholders(v) for k, v in value.items()}
    if key in ("items", "additionalProperties", "prefixItems", "anyOf", "oneOf", "allOf"):
        return with_placeholders(value) if not isinstance(value, bool) else value
    return value


def _inline(model: Any) -> dict[str, Any]:
    schema = model.model_json_schema(by_alias=True)
    schema.pop("title", None)
    return schema


def _params(model: Any) -> dict[str, Any]:
    """A parameter model's schema, self-contained and accepting placeholders."""
    schema = _inline(model)
    defs = schema.pop("$defs", None)
    if defs:
        schema = _resolve(schema, defs)
    return _inside(schema)


def _resolve(schema: Any, defs: dict[str, Any]) -> Any:
    if isinstance(schema, list):
        return [_resolve(s, defs) for s in schema]
    if not isinstance(schema, dict):
        return schema
    if "$ref" in schema and schema["$ref"].startswith("#/$defs/"):
        return _resolve(defs[schema["$ref"].split("/")[-1]], defs)
    return {k: _resolve(v, defs) for k, v in schema.items()}


def _decorations() -> dict[str, Any]:
    props = _inside(_inline(Decorations))["properties"]
    props["expect"] = {"anyOf": [_COND, {"type": "array", "items": _COND}],
                       "description": "condition(s) that must hold afterwards"}
    props["fallback"] = {"anyOf": [_NODE, _NODES], "description": "run if this node fails"}
    return props


def _macro_calls(decorations: dict[str, Any], reserved: list[str]) -> list[dict[str, Any]]:
    """One closed variant per shipped macro, and an open one for the task's own macros."""
    variants: list[dict[str, Any]] = []
    for name, macro in shipped_macros().items():
        args = {p: {**with_placeholders(_PARAM_TYPES[d.type]), "description": d.doc or d.type}
                for p, d in macro.params.items()}
        required = [p for p, d in macro.params.items() if d.default is None]
        variants.append({
            "type": "object", "description": macro.doc or f"the shipped macro {name}",
            "properties": {"do": {"const": name},
                           "with": {"type": "object", "properties": args, "required": required,
                                    "additionalProperties": False},
                           **decorations},
            "required": ["do", "with"] if required else ["do"], "additionalProperties": False,
        })
        reserved.append(name)
    variants.append({"type": "object", "description": "a call of a macro of this task or of an "
                     "included library", "properties": {"do": {"type": "string", "not": {
                         "enum": reserved}}, "with": {"type": "object"}, **decorations},
                     "required": ["do"], "additionalProperties": False})
    return variants


def _conditions(nodes: dict[str, Any]) -> list[dict[str, Any]]:
    variants: list[dict[str, Any]] = [{"type": "string", "enum": [
        n for n, s in nodes.items() if s.kind == "condition"]}]
    for name, spec in nodes.items():
        if spec.kind != "condition":
            continue
        params = _params(spec.params)
        variants.append({"type": "object", "description": spec.summary,
                         "properties": {name: params}, "required": [name],
                         "additionalProperties": False})
        if spec.primary:
            others = {k: v for k, v in params.get("properties", {}).items() if k != spec.primary}
            primary = params.get("properties", {}).get(spec.primary, {})
            variants.append({"type": "object", "description": f"{spec.summary} (short form)",
                             "properties": {name: primary, **others}, "required": [name],
                             "additionalProperties": False})
    for combinator in ("all", "any"):
        variants.append({"type": "object", "required": [combinator], "additionalProperties": False,
                         "properties": {combinator: {"type": "array", "items": _COND}}})
    variants.append({"type": "object", "required": ["not"], "additionalProperties": False,
                     "properties": {"not": _COND}})
    return variants


def _forms(decorations: dict[str, Any]) -> list[dict[str, Any]]:
    forms = []
    for key in NODE_FORMS:
        if key == "do":
            continue
        props = {**decorations, key: _NODES if key in ("sequence", "parallel", "repeat",
                                                        "fallback") else _COND}
        if key == "guard":
            props["steps"] = _NODES
        extra: dict[str, Any] = {}
        if key == "repeat":
            count = with_placeholders({"type": "integer", "minimum": 1})
            props.update(until=_COND, count=count, max_iterations=count)
            extra["oneOf"] = [{"required": ["until"]}, {"required": ["count"]}]
        if key == "parallel":
            props["policy"] = {"enum": ["all", "one"]}
        forms.append({"type": "object", "properties": props, "required": [key],
                      "additionalProperties": False, **extra})
    return forms


def _world(catalog: Catalog | None) -> dict[str, Any]:
    if catalog is None or not catalog.worlds:
        return _inline(TaskModel)["properties"]["world"]
    variants = [{"type": "object", "description": info.summary,
                 "properties": {"name": {"const": name}, "with": _params(info.params)},
                 "required": ["name"], "additionalProperties": False}
                for name, info in catalog.worlds.items()]
    return {"anyOf": variants, "description": "the world and its parameters"}


def task_json_schema(catalog: Catalog | None = None) -> dict[str, Any]:
    """The schema; with ``catalog``, the worlds' parameters are described too."""
    nodes = specs()
    decorations = _decorations()
    steps = []
    for name, spec in nodes.items():
        if spec.kind != "primitive":
            continue
        steps.append({
            "type": "object", "description": spec.summary,
            "properties": {"do": {"const": name}, "with": _params(spec.params), **decorations},
            "required": ["do"], "additionalProperties": False,
        })
    reserved = list(nodes)
    task = _inline(TaskModel)
    task.pop("$defs", None)
    task["oneOf"] = [{"required": ["sheet"]}, {"required": ["stack"]}]
    task["properties"].update(
        steps=_NODES, success={"type": "array", "items": _COND},
        macros={"type": "object", "additionalProperties": {"$ref": "#/$defs/macro"}},
        sheet={"$ref": "#/$defs/sheet"}, stack={"$ref": "#/$defs/stack"},
        world=_world(catalog), timeout_s=with_placeholders(task["properties"]["timeout_s"]),
        params={"type": "object", "additionalProperties": {"$ref": "#/$defs/param"}},
    )
    macro = _inline(MacroModel)
    param = macro.pop("$defs", {}).get("ParamDecl", {})
    macro["properties"].update(steps=_NODES, params={"type": "object", "additionalProperties":
                                                     {"$ref": "#/$defs/param"}})
    library = _inline(LibraryModel)
    library["properties"]["macros"] = {"type": "object",
                                       "additionalProperties": {"$ref": "#/$defs/macro"}}
    defs = {
        "node": {"anyOf": [*steps, *_macro_calls(decorations, reserved), *_forms(decorations)]},
        "condition": {"anyOf": _conditions(nodes)},
        "macro": macro, "param": param, "library": library,
        "sheet": _params(SheetModel), "stack": _params(StackModel),
    }
    if catalog is not None:
        task["properties"]["robot"] = {"enum": sorted(catalog.robots),
                                       "description": "the robot that runs the task"}
        markers = defs["sheet"]["properties"]["markers"]
        if catalog.colours:
            mapping = markers["anyOf"][0] if "anyOf" in markers else markers
            mapping["additionalProperties"] = {"enum": sorted(catalog.colours)}
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": "paperhand/task@1",
        "title": "paperhand task or macro library",
        "anyOf": [task, {"$ref": "#/$defs/library"}],
        "$defs": defs,
    }
