"""An XSD for an exported tree, built the way BehaviorTree.CPP's ``writeTreeXSD`` builds one
from its factory: one element type per node model, a port without a default is a required
attribute, control nodes take any number of children and decorators exactly one. Validating an
export against it with ``xmllint`` checks it against BehaviorTree.CPP's rules without a C++
build."""

from __future__ import annotations

import xml.etree.ElementTree as ET

XS = "http://www.w3.org/2001/XMLSchema"
BUILTIN = {
    "Sequence": ("Control", {}), "ReactiveSequence": ("Control", {}),
    "Fallback": ("Control", {}), "ReactiveFallback": ("Control", {}),
    "Parallel": ("Control", {"success_count": ("int", "-1"), "failure_count": ("int", "1")}),
    "Inverter": ("Decorator", {}),
    "RetryUntilSuccessful": ("Decorator", {"num_attempts": ("int", None)}),
    "Timeout": ("Decorator", {"msec": ("unsigned", None)}),
}
TYPES = {"int": "xs:integer", "unsigned": "xs:nonNegativeInteger", "double": "xs:double",
         "bool": "xs:boolean"}


def _x(parent: ET.Element, tag: str, **attributes: str) -> ET.Element:
    return ET.SubElement(parent, f"{{{XS}}}{tag}", attributes)


def btcpp_xsd(document: ET.Element) -> str:
    """The XSD of the node models the BehaviorTree.CPP ``document`` declares, plus built-ins."""
    models = dict(BUILTIN)
    for entry in document.find("TreeNodesModel"):
        ports = {p.get("name"): (p.get("type"), p.get("default")) for p in entry}
        models[entry.get("ID")] = (entry.tag, ports)
    ET.register_namespace("xs", XS)
    schema = ET.Element(f"{{{XS}}}schema", elementFormDefault="qualified")
    root = _x(_x(schema, "element", name="root"), "complexType")
    sequence = _x(root, "sequence")
    _x(sequence, "element", name="BehaviorTree", type="behaviorTreeType", minOccurs="1",
       maxOccurs="unbounded")
    model = _x(_x(sequence, "element", name="TreeNodesModel", minOccurs="0"), "complexType")
    _x(_x(model, "sequence"), "any", minOccurs="0", maxOccurs="unbounded",
       processContents="skip")
    _x(root, "attribute", name="BTCPP_format", type="xs:string", use="required")
    _x(root, "attribute", name="main_tree_to_execute", type="xs:string", use="optional")
    tree = _x(schema, "complexType", name="behaviorTreeType")
    _x(_x(tree, "sequence"), "group", ref="treeNodesGroup", minOccurs="1", maxOccurs="1")
    _x(tree, "attribute", name="ID", type="xs:string", use="required")
    choice = _x(_x(schema, "group", name="treeNodesGroup"), "choice")
    for node_id, (kind, ports) in models.items():
        _x(choice, "element", name=node_id, type=f"{node_id}Type")
        node_type = _x(schema, "complexType", name=f"{node_id}Type")
        if kind in ("Control", "Decorator"):
            many = "unbounded" if kind == "Control" else "1"
            _x(_x(node_type, "sequence"), "group", ref="treeNodesGroup",
               minOccurs="1" if kind == "Decorator" else "0", maxOccurs=many)
        _x(node_type, "attribute", name="name", type="xs:string", use="optional")
        for port, (port_type, default) in ports.items():
            _x(node_type, "attribute", name=port, type=TYPES.get(port_type, "xs:string"),
               use="required" if default is None else "optional")
    ET.indent(schema)
    return ET.tostring(schema, "unicode")
