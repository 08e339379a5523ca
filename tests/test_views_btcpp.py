"""BehaviorTree.CPP v4 export: every node type used is built in or declared with its ports."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import py_trees
from _trace_double import SPECS, CornerNear, CornerParams, Stroke, StrokeParams, sample_tree

from paperhand.behaviours.guard import Guard
from paperhand.behaviours.logic import Not
from paperhand.behaviours.repeat_until import RepeatUntil
from paperhand.behaviours.sim_timeout import SimTimeout
from paperhand.views.btcpp import to_btcpp_xml

BUILTIN = {"Sequence", "ReactiveSequence", "Fallback", "ReactiveFallback", "Parallel",
           "Inverter", "RetryUntilSuccessful", "Timeout"}


def _document(tree) -> ET.Element:
    return ET.fromstring(to_btcpp_xml(tree, SPECS).encode())


def test_document_is_btcpp_v4_with_a_model_of_every_primitive():
    document = _document(sample_tree())
    assert document.tag == "root" and document.get("BTCPP_format") == "4"
    trees = document.findall("BehaviorTree")
    assert len(trees) == 1 and trees[0].get("ID") == document.get("main_tree_to_execute") == "task"
    model = {entry.get("ID"): entry for entry in document.find("TreeNodesModel")}
    assert model["stroke"].tag == "Action" and model["corner_near"].tag == "Condition"
    ports = {port.get("name"): port.attrib for port in model["stroke"]}
    assert ports["duration_s"] == {"name": "duration_s", "type": "double", "default": "0.2"}
    assert ports["label"]["type"] == "std::string"
    sequence = trees[0][0]
    assert sequence.tag == "Sequence" and sequence.get("name") == "task"
    assert [child.tag for child in sequence] == ["stroke", "Fallback", "RetryUntilSuccessful"]
    assert sequence[0].attrib == {"name": "stroke", "duration_s": "0.2", "label": "stroke"}
    assert sequence[2].get("num_attempts") == "100"


def test_paperhand_control_nodes_map_to_btcpp_or_are_declared():
    body = py_trees.composites.Sequence("body", memory=True, children=[
        SimTimeout("timeout 2s", Stroke("stroke", StrokeParams()), 2.0),
        Guard("guarded", Not("not near", [CornerNear("near", CornerParams())]),
              Stroke("stroke", StrokeParams(label="b"))),
    ])
    root = RepeatUntil("repeat", body, CornerNear("done", CornerParams(within_mm=1.0)))
    document = _document(root)
    model = {entry.get("ID"): entry for entry in document.find("TreeNodesModel")}
    assert model["RepeatUntil"].tag == "Control"
    used = {element.tag for element in document.find("BehaviorTree").iter()}
    assert used <= BUILTIN | set(model) | {"BehaviorTree"}
    timeout = document.find(".//Timeout")
    assert timeout.get("msec") == "2000" and timeout[0].tag == "stroke"
    guard = document.find(".//ReactiveSequence")
    assert [child.tag for child in guard] == ["Inverter", "stroke"]
    assert document.find(".//RepeatUntil").get("max_iterations") == "1000"
    for element in document.find("BehaviorTree").iter():
        if element.tag in model:
            declared = {port.get("name") for port in model[element.tag]}
            assert set(element.attrib) - {"name"} <= declared
