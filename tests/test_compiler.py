"""Compiled trees have the documented shape and names that read like the diagram."""

from __future__ import annotations

import py_trees

from paperhand.behaviours.guard import Guard
from paperhand.behaviours.repeat_until import RepeatUntil
from paperhand.behaviours.sim_timeout import SimTimeout
from paperhand.tasks.compiler import compile_task


def shape(node: py_trees.behaviour.Behaviour) -> tuple:
    return (type(node).__name__, node.name, tuple(shape(c) for c in node.children))


def test_decorations_wrap_from_the_inside_out(write, load):
    tree = compile_task(load(write("""\
        steps:
          - do: t_work
            with: {tag: x}
            expect: {t_flag: done}
            timeout_s: 2
            retry: 3
            fallback: {do: t_work, with: {tag: y}}
        """)))
    (selector,) = tree.root.children
    assert isinstance(selector, py_trees.composites.Selector)
    retry, alternative = selector.children
    assert isinstance(retry, py_trees.decorators.Retry) and retry.num_failures == 4
    timeout = retry.decorated
    assert isinstance(timeout, SimTimeout) and timeout.duration_s == 2
    checked = timeout.decorated
    assert shape(checked) == ("Sequence", "t_work[x] + expect",
                              (("Work", "t_work[x]", ()), ("Flag", "t_flag[done]", ())))
    assert alternative.name == "t_work[y]"


def test_macro_calls_name_their_primitives_after_the_diagram(write, load):
    tree = compile_task(load(write("""\
        macros:
          valley_fold:
            params: {bring: {type: point}, onto: {type: point}}
            steps:
              - {do: t_touch, with: {points: ["${bring}", "${onto}"]}}
              - {do: t_work, with: {tag: press}}
          twice:
            steps:
              - {do: valley_fold, with: {bring: C, onto: A}}
              - {do: valley_fold, with: {bring: B, onto: D}}
        steps: [{do: twice}]
        """)))
    twice = tree.root.children[0]
    assert twice.name == "twice"
    first, second = twice.children
    assert first.name == "twice / valley_fold[C→A]"
    assert [c.name for c in first.children] == ["valley_fold[C→A] / t_touch",
                                                "valley_fold[C→A] / t_work[press]"]
    assert second.children[0].name == "valley_fold[B→D] / t_touch"


def test_composites(write, load):
    tree = compile_task(load(write("""\
        steps:
          - repeat: [{do: t_work}, {do: t_work}]
            until: {t_flag: done}
          - guard: {not: {t_flag: stop}}
            steps: [{do: t_work}]
          - parallel: [{do: t_work}, {do: t_work}]
            policy: one
          - fallback: [{do: t_work}, {check: {t_flag: ok}}]
        """)))
    repeat, guard, parallel, selector = tree.root.children
    assert isinstance(repeat, RepeatUntil) and repeat.name == "repeat until t_flag[done]"
    assert [type(c).__name__ for c in repeat.children] == ["Sequence", "Flag"]
    assert isinstance(guard, Guard) and guard.name == "while not t_flag[stop]"
    assert isinstance(parallel, py_trees.composites.Parallel)
    assert isinstance(parallel.policy, py_trees.common.ParallelPolicy.SuccessOnOne)
    assert isinstance(selector, py_trees.composites.Selector)


def test_py_trees_own_views_work_on_compiled_trees(write, load):
    tree = compile_task(load(write("steps: [{do: t_work, retry: 1}]\n")))
    assert "t_work[work]" in py_trees.display.unicode_tree(tree.root)
    assert py_trees.display.dot_tree(tree.root).to_string().startswith("digraph")
