"""What the §6.2 routine counts as an overlap, on scripted camera counts (no simulator): its
feed guard and the end of its returns are the same condition."""

import types

import py_trees
import pytest

from paperhand.behaviours import stack_vision
from paperhand.behaviours.context import RunContext
from paperhand.session import load
from paperhand.tasks.compiler import compile_task

X_THD, X_SEP = 15.0, 55.0


def _no_overlap_conditions():
    tree = compile_task(load("sheet-separation-fast", {}))
    root = getattr(tree, "root", tree)
    return [node for node in root.iterate() if type(node).__name__ == "Any"]


@pytest.mark.parametrize(
    ("rear_edges_mm", "overlap"),
    [
        ([30.0], False),  # one sheet out
        ([30.0, 16.0], True),  # two
        ([58.0, 16.0], False),  # the top one leaving past x_sep, the next one past x_thd
        ([58.0, 30.0, 16.0], True),  # leaving, and two more
        ([70.0, 58.0], True),  # two past x_sep: a bundle leaving
    ],
)
def test_a_sheet_leaving_past_x_sep_is_not_an_overlap(monkeypatch, rear_edges_mm, overlap):
    """Strips are counted past each threshold from the sheets' rear edges (one strip each)."""

    def strips_past(context, camera, x_mm):
        return float(sum(edge > x_mm for edge in rear_edges_mm))

    monkeypatch.setattr(stack_vision, "strips_past", strips_past)
    context = RunContext(robot=types.SimpleNamespace(time_s=0.0), sheet=None)
    conditions = _no_overlap_conditions()
    assert len(conditions) == 2  # the feed guard's and the returns' until
    for condition in conditions:
        for node in condition.iterate():
            node.setup(context=context)
        condition.tick_once()
        holds = condition.status == py_trees.common.Status.SUCCESS
        assert holds is not overlap, condition.name
