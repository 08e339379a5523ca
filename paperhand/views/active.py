"""Which primitives are running now: the line a live view or a video frame shows."""

from __future__ import annotations

import py_trees
from py_trees.common import Status

from paperhand.behaviours.base import Primitive
from paperhand.trace.node_ids import root_of


def active_primitives(tree: py_trees.trees.BehaviourTree | py_trees.behaviour.Behaviour) -> str:
    """Names of the running primitives (several under a parallel), or ``""``."""
    running = [
        node.name
        for node in root_of(tree).iterate()
        if isinstance(node, Primitive) and node.status == Status.RUNNING
    ]
    return " | ".join(running)
