"""Compile a :class:`TaskGraph` into a py_trees behaviour tree.

| graph | py_trees |
|---|---|
| step | the primitive's behaviour class, named ``primitive[label]`` |
| sequence / macro call | ``Sequence(memory=True)`` |
| fallback | ``Selector(memory=True)`` |
| parallel all / one | ``Parallel(SuccessOnAll / SuccessOnOne)`` |
| repeat | :class:`RepeatUntil` |
| guard | :class:`Guard` |
| check, condition | the condition's behaviour; ``not/all/any`` → :mod:`behaviours.logic` |

Decorations wrap a node from the inside out: ``expect`` (a sequence: node, then each check),
``timeout_s`` (:class:`SimTimeout`, robot time), ``retry`` (``Retry``), ``fallback``
(a selector: node, then the fallback). The task's ``success`` block runs last, as checks.
"""

from __future__ import annotations

import py_trees

from paperhand.behaviours.guard import Guard
from paperhand.behaviours.logic import All, Any, Not
from paperhand.behaviours.repeat_until import RepeatUntil
from paperhand.behaviours.sim_timeout import SimTimeout
from paperhand.tasks.graph import ConditionIR, NodeIR, TaskGraph

Behaviour = py_trees.behaviour.Behaviour


def compile_condition(condition: ConditionIR) -> Behaviour:
    if condition.kind == "leaf":
        assert condition.spec is not None
        return condition.spec.behaviour(condition.name, condition.params)
    children = [compile_condition(c) for c in condition.children]
    combinator = {"not": Not, "all": All, "any": Any}[condition.kind]
    return combinator(condition.name, children)


def _sequence(name: str, children: list[Behaviour]) -> Behaviour:
    if len(children) == 1:
        return children[0]
    return py_trees.composites.Sequence(name, memory=True, children=children)


def compile_node(node: NodeIR) -> Behaviour:
    behaviour = _core(node)
    if node.expect:
        checks = [compile_condition(c) for c in node.expect]
        behaviour = py_trees.composites.Sequence(
            f"{node.name} + expect", memory=True, children=[behaviour, *checks]
        )
    if node.timeout_s is not None:
        behaviour = SimTimeout(f"timeout {node.timeout_s:g}s", behaviour, node.timeout_s)
    if node.retry:
        behaviour = py_trees.decorators.Retry(f"retry ×{node.retry}", behaviour, node.retry + 1)
    if node.fallback:
        alternative = _sequence("fallback", [compile_node(n) for n in node.fallback])
        behaviour = py_trees.composites.Selector(
            f"{node.name} or fallback", memory=True, children=[behaviour, alternative]
        )
    return behaviour


def _core(node: NodeIR) -> Behaviour:
    children = [compile_node(c) for c in node.children]
    match node.kind:
        case "step":
            assert node.spec is not None
            return node.spec.behaviour(node.name, node.params)
        case "check":
            assert node.condition is not None
            return compile_condition(node.condition)
        case "sequence":
            return py_trees.composites.Sequence(node.name, memory=True, children=children)
        case "selector":
            return py_trees.composites.Selector(node.name, memory=True, children=children)
        case "parallel":
            policy = (py_trees.common.ParallelPolicy.SuccessOnAll(synchronise=True)
                      if node.policy == "all" else py_trees.common.ParallelPolicy.SuccessOnOne())
            return py_trees.composites.Parallel(node.name, policy=policy, children=children)
        case "repeat":
            body = _sequence("body", children)
            condition = compile_condition(node.condition) if node.condition else None
            return RepeatUntil(node.name, body, condition, node.count, node.max_iterations)
        case "guard":
            assert node.condition is not None
            return Guard(node.name, compile_condition(node.condition),
                         _sequence("body", children))
    raise ValueError(f"unknown node kind {node.kind!r}")


def compile_task(graph: TaskGraph) -> py_trees.trees.BehaviourTree:
    """The whole task as a tree: the steps, then the success checks."""
    steps = [compile_node(n) for n in graph.steps]
    root_children: list[Behaviour] = steps
    if graph.success:
        root_children = [
            py_trees.composites.Sequence("steps", memory=True, children=steps),
            py_trees.composites.Sequence(
                "success", memory=True, children=[compile_condition(c) for c in graph.success]
            ),
        ]
    root = py_trees.composites.Sequence(graph.name, memory=True, children=root_children)
    return py_trees.trees.BehaviourTree(root)
