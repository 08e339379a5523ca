"""Stable node ids by tree position, so traces of two runs of one task line up.

py_trees gives each behaviour a fresh uuid per run; the trace names a node by its path of
child indices instead: the root is ``"0"``, its second child ``"0.1"``, that one's first child
``"0.1.0"``.
"""

from __future__ import annotations

import uuid
from collections.abc import Iterator
from typing import Any

import py_trees


def root_of(tree: py_trees.trees.BehaviourTree | py_trees.behaviour.Behaviour) -> Any:
    """The root behaviour of a tree, or the behaviour itself."""
    return tree.root if isinstance(tree, py_trees.trees.BehaviourTree) else tree


def walk(
    root: py_trees.behaviour.Behaviour, path: str = "0", parent: str | None = None
) -> Iterator[tuple[str, str | None, py_trees.behaviour.Behaviour]]:
    """Every node in depth-first order as (id, parent id, behaviour)."""
    yield path, parent, root
    for index, child in enumerate(root.children):
        yield from walk(child, f"{path}.{index}", path)


def ids_by_uuid(root: py_trees.behaviour.Behaviour) -> dict[uuid.UUID, str]:
    return {node.id: node_id for node_id, _, node in walk(root)}


def node_kind(node: py_trees.behaviour.Behaviour) -> str:
    """``primitive``, ``condition``, ``composite``, ``decorator`` or ``behaviour``."""
    from paperhand.behaviours.base import Condition, Primitive

    if isinstance(node, Primitive):
        return "primitive"
    if isinstance(node, Condition):
        return "condition"
    if isinstance(node, py_trees.composites.Composite):
        return "composite"
    if isinstance(node, py_trees.decorators.Decorator):
        return "decorator"
    return "behaviour"


def node_params(node: py_trees.behaviour.Behaviour) -> dict[str, Any]:
    """A paperhand node's validated parameters as JSON values, or ``{}``."""
    params = getattr(node, "params", None)
    if params is None or not hasattr(params, "model_dump"):
        return {}
    return params.model_dump(mode="json")


def describe_tree(root: py_trees.behaviour.Behaviour) -> list[dict[str, Any]]:
    """The static shape of the tree: one dict per node, in depth-first order."""
    return [
        {
            "id": node_id,
            "parent": parent,
            "name": node.name,
            "type": type(node).__name__,
            "kind": node_kind(node),
            "params": node_params(node),
        }
        for node_id, parent, node in walk(root)
    ]
