"""A compiled tree as BehaviorTree.CPP v4 XML, with a TreeNodesModel that Groot2 can open.

| py_trees / paperhand | BehaviorTree.CPP v4 |
|---|---|
| ``Sequence(memory=True)`` / ``memory=False`` | ``Sequence`` / ``ReactiveSequence`` |
| ``Selector(memory=True)`` / ``memory=False`` | ``Fallback`` / ``ReactiveFallback`` |
| ``Parallel`` (all / one) | ``Parallel success_count="-1"`` / ``"1"`` |
| ``Guard`` (condition re-checked every tick) | ``ReactiveSequence`` |
| ``Retry`` / ``SimTimeout`` / ``Inverter``, ``Not`` | ``RetryUntilSuccessful`` / ``Timeout`` / ``Inverter`` |
| ``All`` / ``Any`` | ``Sequence`` / ``Fallback`` |
| ``RepeatUntil`` | ``RepeatUntil`` (a Control node declared in the model, ports ``count`` and
``max_iterations``, ``count="0"`` meaning until its condition) |
| primitive / condition | ``Action`` / ``Condition``, ID = YAML name, ports = parameters |
| the task's ``timeout_s`` | a root ``Timeout`` (BehaviorTree.CPP's counts wall-clock time, the
task's robot time) |

Port values are written as BehaviorTree.CPP strings: lists joined with ``;`` and typed as
``std::vector<...>``, booleans as ``true``/``false``. Every port of the model has a default or
is set on every instance (a required parameter); an optional parameter without a default
(``at_least: null``) is a ``std::string`` whose empty default means unset. The model lists the nodes that the tree uses.
"""

from __future__ import annotations

import json
import types
import typing
import xml.etree.ElementTree as ET
from collections.abc import Mapping
from typing import Any

import py_trees
from pydantic.fields import FieldInfo

from paperhand.behaviours.guard import Guard
from paperhand.behaviours.logic import All, Not
from paperhand.behaviours.logic import Any as AnyOf
from paperhand.behaviours.registry import NodeSpec
from paperhand.behaviours.repeat_until import RepeatUntil
from paperhand.behaviours.sim_timeout import SimTimeout
from paperhand.trace.node_ids import root_of

RESERVED_PORTS = ("ID", "name")
PORT_TYPES = {float: "double", int: "int", bool: "bool", str: "std::string"}


def port_name(field: str) -> str:
    """A parameter name usable as a port (``name`` and ``ID`` are BehaviorTree.CPP's own)."""
    return f"{field}_" if field in RESERVED_PORTS or field.startswith("_") else field


def port_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, list | tuple):
        return ";".join(port_value(item) for item in value)
    if isinstance(value, dict):
        return json.dumps(value, separators=(",", ":"))
    return "" if value is None else str(value)


def _port_type(annotation: Any) -> str:
    if annotation in PORT_TYPES:
        return PORT_TYPES[annotation]
    origin = typing.get_origin(annotation)
    args = typing.get_args(annotation)
    if origin is typing.Annotated:
        return _port_type(args[0])
    if origin in (typing.Union, types.UnionType):
        options = [arg for arg in args if arg is not type(None)]
        if len(options) == 1:
            return _port_type(options[0])
    if origin in (tuple, list) and args:
        items = {_port_type(arg) for arg in args if arg is not Ellipsis}
        if len(items) == 1 and (item := items.pop()) in PORT_TYPES.values():
            return f"std::vector<{item}>"
    return "std::string"


def _port_description(field: FieldInfo) -> str:
    extra = field.json_schema_extra if isinstance(field.json_schema_extra, dict) else {}
    unit = f" [{extra['unit']}]" if "unit" in extra else ""
    return f"{field.description or ''}{unit}".strip()


def _model_entry(spec: NodeSpec) -> ET.Element:
    entry = ET.Element("Action" if spec.kind == "primitive" else "Condition", ID=spec.name)
    for field_name, field in spec.params.model_fields.items():
        port = ET.SubElement(entry, "input_port", name=port_name(field_name),
                             type=_port_type(field.annotation))
        description = _port_description(field)
        if field.is_required():
            pass  # no default: every instance sets it, as the task language requires
        elif (default := field.get_default(call_default_factory=True)) is None:
            port.set("type", "std::string")
            port.set("default", "")
            description = f"{description} (empty: unset)".strip()
        else:
            port.set("default", port_value(json.loads(json.dumps(default, default=str))))
        port.text = description or None
    return entry


REPEAT_PORTS = {"count": ("0", "iterations; 0: until the condition (the last child) holds"),
                "max_iterations": ("1000", "bound on the iterations")}


class _Exporter:
    def __init__(self, specs: Mapping[str, NodeSpec]) -> None:
        self.by_class = {}
        for spec in specs.values():
            self.by_class.setdefault(spec.behaviour, spec)
        self.custom: dict[str, ET.Element] = {}
        self.used: dict[str, NodeSpec] = {}

    def element(self, node: py_trees.behaviour.Behaviour) -> ET.Element:
        spec = self.by_class.get(type(node))
        if spec is not None:
            return self._leaf(node, spec)
        tag, attributes = self._control(node)
        element = ET.Element(tag, {"name": node.name, **attributes})
        for child in node.children:
            element.append(self.element(child))
        return element

    def _leaf(self, node: py_trees.behaviour.Behaviour, spec: NodeSpec) -> ET.Element:
        self.used.setdefault(spec.name, spec)
        element = ET.Element(spec.name, name=node.name)
        params = getattr(node, "params", None)
        values = params.model_dump(mode="json") if params is not None else {}
        for field_name, value in values.items():
            if value is not None:
                element.set(port_name(field_name), port_value(value))
        return element

    def _control(self, node: py_trees.behaviour.Behaviour) -> tuple[str, dict[str, str]]:
        if isinstance(node, Guard):
            return "ReactiveSequence", {}
        if isinstance(node, All):
            return "Sequence", {}
        if isinstance(node, AnyOf):
            return "Fallback", {}
        if isinstance(node, Not | py_trees.decorators.Inverter):
            return "Inverter", {}
        if isinstance(node, SimTimeout):
            return "Timeout", {"msec": str(round(node.duration_s * 1000))}
        if isinstance(node, py_trees.decorators.Retry):
            return "RetryUntilSuccessful", {"num_attempts": str(node.num_failures)}
        if isinstance(node, RepeatUntil):
            ports = {"count": str(node.count or 0), "max_iterations": str(node.max_iterations)}
            return self._declared("Control", "RepeatUntil", ports)
        if isinstance(node, py_trees.composites.Sequence):
            return ("Sequence" if node.memory else "ReactiveSequence"), {}
        if isinstance(node, py_trees.composites.Selector):
            return ("Fallback" if node.memory else "ReactiveFallback"), {}
        if isinstance(node, py_trees.composites.Parallel):
            one = isinstance(node.policy, py_trees.common.ParallelPolicy.SuccessOnOne)
            return "Parallel", {"success_count": "1" if one else "-1", "failure_count": "1"}
        if isinstance(node, py_trees.composites.Composite):
            return self._declared("Control", type(node).__name__, {})
        if isinstance(node, py_trees.decorators.Decorator):
            return self._declared("Decorator", type(node).__name__, {})
        return self._declared("Action", type(node).__name__, {})

    def _declared(self, kind: str, node_id: str, ports: dict[str, str]) -> tuple[str, dict]:
        """A node type BehaviorTree.CPP does not ship: used by ID, declared in the model with
        one fixed list of ports."""
        if node_id not in self.custom:
            entry = self.custom[node_id] = ET.Element(kind, ID=node_id)
            fixed = REPEAT_PORTS if node_id == "RepeatUntil" else {}
            for port, (default, text) in fixed.items():
                element = ET.SubElement(entry, "input_port", name=port, type="int",
                                        default=default)
                element.text = text
        return node_id, ports


def to_btcpp_xml(
    tree: py_trees.trees.BehaviourTree | py_trees.behaviour.Behaviour,
    specs: Mapping[str, NodeSpec],
    timeout_s: float | None = None,
) -> str:
    """The tree as a BehaviorTree.CPP v4 document; the TreeNodesModel holds the ``specs`` the
    tree uses. ``timeout_s``: the task's bound, exported as a root ``Timeout``."""
    root = root_of(tree)
    exporter = _Exporter(specs)
    document = ET.Element("root", BTCPP_format="4", main_tree_to_execute=root.name)
    behaviour_tree = ET.SubElement(document, "BehaviorTree", ID=root.name)
    body = exporter.element(root)
    if timeout_s is not None:
        bound = ET.SubElement(behaviour_tree, "Timeout", name=f"task timeout {timeout_s:g}s",
                              msec=str(round(timeout_s * 1000)))
        bound.append(body)
    else:
        behaviour_tree.append(body)
    model = ET.SubElement(document, "TreeNodesModel")
    for spec in sorted(exporter.used.values(), key=lambda s: s.name):
        model.append(_model_entry(spec))
    for entry in exporter.custom.values():
        model.append(entry)
    ET.indent(document)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(document, "unicode") + "\n"
