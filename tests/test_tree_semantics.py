"""Compiled trees behave as docs/task-language.md says, on the robot's clock."""

from __future__ import annotations

import py_trees
import pytest
from doubles import ScriptedHandArm

from paperhand.behaviours.context import RunContext
from paperhand.behaviours.sim_timeout import SimTimeout
from paperhand.tasks.compiler import compile_task
from paperhand.tasks.runner import run_tree


def run(write, load, steps: str, state: dict | None = None, timeout_s: float = 5.0):
    graph = load(write(steps))
    tree = compile_task(graph)
    robot = ScriptedHandArm()
    robot.state.update(state or {})
    outcome = run_tree(tree, RunContext(robot=robot, sheet=graph.sheet), timeout_s, graph.name)
    return outcome, robot, tree


def test_sequence_runs_steps_in_order_in_robot_time(write, load):
    outcome, robot, _ = run(write, load, """\
        steps:
          - {do: t_work, with: {tag: a, duration_s: 0.1}}
          - {do: t_work, with: {tag: b, duration_s: 0.2}}
        """)
    assert outcome.status == "SUCCESS"
    assert [e for _, e in robot.log] == ["start a", "end a", "start b", "end b"]
    assert robot.log[1][0] == pytest.approx(0.1)
    assert robot.log[3][0] == pytest.approx(0.3)
    assert outcome.sim_time_s == pytest.approx(0.3)
    assert outcome.durations_s == pytest.approx({"t_work[a]": 0.1, "t_work[b]": 0.2})


def test_timeout_counts_robot_time_not_wall_time(write, load):
    outcome, robot, _ = run(write, load, """\
        steps:
          - {do: t_work, with: {tag: slow, duration_s: 1.0}, timeout_s: 0.25}
        """)
    assert outcome.status == "FAILURE"
    assert "timed out after 0.25 s of robot time" in outcome.reason
    assert outcome.sim_time_s == pytest.approx(0.25)
    assert robot.log[-1] == (pytest.approx(0.25), "stop slow")


def test_sim_timeout_does_not_read_the_wall_clock(monkeypatch):
    import time

    monkeypatch.setattr(time, "monotonic", lambda: pytest.fail("wall clock read"))
    robot = ScriptedHandArm()
    child = py_trees.behaviours.Running(name="forever")
    timeout = SimTimeout("t", child, 0.05)
    from paperhand.sheet import SheetSpec

    timeout.setup(context=RunContext(robot=robot, sheet=SheetSpec((1.0, 1.0))))
    statuses = []
    for _ in range(7):
        timeout.tick_once()
        statuses.append(timeout.status)
        robot.advance()
    assert statuses[:5] == [py_trees.common.Status.RUNNING] * 5
    assert statuses[5] == py_trees.common.Status.FAILURE


def test_retry_reruns_a_failing_step_then_gives_up(write, load):
    outcome, robot, _ = run(write, load, """\
        steps:
          - {do: t_work, with: {tag: x, outcome: failure}, retry: 2}
        """)
    assert outcome.status == "FAILURE"
    assert [e for _, e in robot.log].count("start x") == 3
    assert "x failed as scripted" in outcome.reason


def test_fallback_runs_when_the_step_fails(write, load):
    outcome, robot, _ = run(write, load, """\
        steps:
          - do: t_work
            with: {tag: first, outcome: failure}
            fallback: {do: t_work, with: {tag: rescue}}
        """)
    assert outcome.status == "SUCCESS"
    assert [e for _, e in robot.log] == ["start first", "end first", "start rescue", "end rescue"]


def test_expect_fails_the_step_when_the_check_does_not_hold(write, load):
    outcome, _, _ = run(write, load, """\
        steps:
          - {do: t_work, expect: {t_flag: done}}
        """)
    assert outcome.status == "FAILURE"
    assert "t_flag[done]" in outcome.reason and "done=0" in outcome.reason


def test_repeat_until_checks_after_each_pass(write, load):
    class Log(list):
        def append(self, item: tuple) -> None:
            super().append(item)
            robot.state["passes"] = sum(1 for _, e in self if e == "end w")

    graph = load(write("""\
        steps:
          - repeat: [{do: t_work, with: {tag: w}}]
            until: {t_flag: passes, at_least: 3}
        """))
    robot = ScriptedHandArm()
    robot.log = Log()
    outcome = run_tree(compile_task(graph), RunContext(robot=robot, sheet=graph.sheet), 5.0, "x")
    assert outcome.status == "SUCCESS"
    assert [e for _, e in robot.log].count("end w") == 3


def test_repeat_count_and_max_iterations(write, load):
    outcome, robot, _ = run(write, load, """\
        steps:
          - repeat: [{do: t_work, with: {tag: w}}]
            count: 4
          - repeat: [{do: t_work, with: {tag: v}}]
            until: {t_flag: never}
            max_iterations: 2
        """)
    events = [e for _, e in robot.log]
    assert events.count("end w") == 4
    assert events.count("end v") == 2
    assert outcome.status == "FAILURE"
    assert "did not hold in 2 passes" in outcome.reason


def test_guard_stops_its_body_as_soon_as_the_condition_breaks(write, load):
    class Breaks(ScriptedHandArm):
        def advance(self) -> None:
            super().advance()
            self.state["ok"] = 0 if self.time_s >= 0.1 else 1

    graph = load(write("""\
        steps:
          - guard: {t_flag: ok}
            steps: [{do: t_work, with: {tag: g, duration_s: 1.0}}]
        """))
    robot = Breaks()
    robot.state["ok"] = 1
    outcome = run_tree(compile_task(graph), RunContext(robot=robot, sheet=graph.sheet), 5.0, "x")
    assert outcome.status == "FAILURE"
    assert robot.log[-1] == (pytest.approx(0.1), "stop g")
    assert "guard broke" in outcome.reason or "ok=0" in outcome.reason


def test_parallel_policies(write, load):
    outcome, robot, _ = run(write, load, """\
        steps:
          - parallel:
              - {do: t_work, with: {tag: short, duration_s: 0.1}}
              - {do: t_work, with: {tag: long, duration_s: 0.3}}
            policy: one
        """)
    assert outcome.status == "SUCCESS"
    assert outcome.sim_time_s == pytest.approx(0.1)
    assert (pytest.approx(0.1), "stop long") in robot.log
    outcome, _, _ = run(write, load, """\
        steps:
          - parallel:
              - {do: t_work, with: {tag: short, duration_s: 0.1}}
              - {do: t_work, with: {tag: long, duration_s: 0.3}}
        """)
    assert outcome.sim_time_s == pytest.approx(0.3)


def test_conditions_combine_with_not_all_any(write, load):
    outcome, _, _ = run(write, load, """\
        steps:
          - check: {all: [{t_flag: a}, {not: {t_flag: b}}, {any: [{t_flag: b}, {t_flag: a}]}]}
        """, state={"a": 1})
    assert outcome.status == "SUCCESS"


def test_task_timeout_ends_the_run(write, load):
    outcome, _, _ = run(write, load, """\
        steps:
          - {do: t_work, with: {duration_s: 10}}
        """, timeout_s=0.5)
    assert outcome.status == "FAILURE"
    assert "task timeout_s of 0.5 s reached while running t_work[work]" in outcome.reason


def test_success_block_is_checked_last(write, load):
    outcome, _, tree = run(write, load, """\
        steps: [{do: t_work}]
        success: [{t_flag: finished}]
        """)
    assert outcome.status == "FAILURE"
    assert [c.name for c in tree.root.children] == ["steps", "success"]


def test_same_task_same_trace(write, load):
    def trace() -> list:
        _, robot, _ = run(write, load, """\
            steps:
              - {do: t_work, with: {tag: a, outcome: failure}, retry: 1,
                 fallback: {do: t_work, with: {tag: b}}}
            """)
        return robot.log

    assert trace() == trace()
