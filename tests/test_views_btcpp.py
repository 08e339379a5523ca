"""BehaviorTree.CPP v4 export: every node type used is built in or declared with its ports."""

from __future__ import annotations

import shutil
import subprocess
import xml.etree.ElementTree as ET

import py_trees
import pytest
from _trace_double import SPECS, CornerNear, CornerParams, Stroke, StrokeParams, sample_tree

from paperhand.behaviours.guard import Guard
from paperhand.behaviours.logic import Not
from paperhand.behaviours.repeat_until import RepeatUntil
from paperhand.behaviours.sim_timeout import SimTimeout
from paperhand.views.btcpp import to_btcpp_xml

TASKS = ["sheet-separation", "sheet-separation-fast", "valley-fold", "valley-fold-bd",
         "two-valley-folds"]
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


BUILTIN_PORTS = {"Timeout": {"msec"}, "RetryUntilSuccessful": {"num_attempts"},
                 "Parallel": {"success_count", "failure_count"}}
PORT_TYPES = {"double", "int", "bool", "std::string", "std::vector<double>", "std::vector<int>",
              "std::vector<std::string>"}


def btcpp_rule_violations(document: ET.Element) -> list[str]:
    """What BehaviorTree.CPP's loader (and the XSD its writeTreeXSD writes) would refuse."""
    problems = []
    model: dict[str, ET.Element] = {}
    for entry in document.find("TreeNodesModel"):
        if entry.get("ID") in model:
            problems.append(f"{entry.get('ID')} declared twice")
        model[entry.get("ID")] = entry
        for port in entry:
            if port.get("type") not in PORT_TYPES:
                problems.append(f"{entry.get('ID')}.{port.get('name')}: type {port.get('type')}")
    used = set()
    for element in document.find("BehaviorTree").iter():
        if element.tag == "BehaviorTree":
            continue
        attributes = set(element.attrib) - {"name"}
        if element.tag in model:
            used.add(element.tag)
            ports = model[element.tag]
            declared = {port.get("name") for port in ports}
            required = {port.get("name") for port in ports if port.get("default") is None}
            problems += [f"{element.tag}: unknown port {a}" for a in attributes - declared]
            problems += [f"{element.tag}: required port {p} unset" for p in required - attributes]
        elif element.tag in BUILTIN:
            problems += [f"{element.tag}: unknown port {a}"
                         for a in attributes - BUILTIN_PORTS.get(element.tag, set())]
        else:
            problems.append(f"{element.tag} is neither built in nor declared")
    problems += [f"{name} declared but not used" for name in set(model) - used]
    return problems


@pytest.mark.parametrize("task", TASKS)
def test_every_shipped_task_exports_a_tree_that_btcpp_accepts(task):
    from paperhand.behaviours.registry import specs
    from paperhand.session import load
    from paperhand.tasks.compiler import compile_task

    graph = load(task)
    document = ET.fromstring(to_btcpp_xml(compile_task(graph), specs(), graph.timeout_s))
    assert btcpp_rule_violations(document) == []
    bound = document.find("BehaviorTree")[0]
    assert bound.tag == "Timeout" and bound.get("msec") == str(round(graph.timeout_s * 1000))


def test_repeat_until_has_one_port_list_whatever_the_tree():
    by_count = RepeatUntil("r", Stroke("s", StrokeParams()), None, count=3)
    by_condition = RepeatUntil("r", Stroke("s", StrokeParams()), CornerNear("c", CornerParams()))
    entries = [next(e for e in _document(root).find("TreeNodesModel") if e.get("ID") ==
                    "RepeatUntil") for root in (by_count, by_condition)]
    assert ET.tostring(entries[0]) == ET.tostring(entries[1])
    assert {p.get("name"): (p.get("type"), p.get("default")) for p in entries[0]} == {
        "count": ("int", "0"), "max_iterations": ("int", "1000")}


@pytest.mark.skipif(shutil.which("xmllint") is None, reason="needs xmllint (libxml2-utils)")
@pytest.mark.parametrize("task", TASKS)
def test_every_shipped_task_validates_against_its_btcpp_xsd(task, tmp_path):
    from btcpp_xsd import btcpp_xsd

    from paperhand.behaviours.registry import specs
    from paperhand.session import load
    from paperhand.tasks.compiler import compile_task

    graph = load(task)
    xml = to_btcpp_xml(compile_task(graph), specs(), graph.timeout_s)
    (tmp_path / "tree.xml").write_text(xml, encoding="utf-8")
    (tmp_path / "tree.xsd").write_text(btcpp_xsd(ET.fromstring(xml)), encoding="utf-8")
    done = subprocess.run(["xmllint", "--noout", "--schema", str(tmp_path / "tree.xsd"),
                           str(tmp_path / "tree.xml")], capture_output=True, text=True,
                          check=False)
    assert done.returncode == 0, done.stderr
