"""Mistakes caught before a run, and what the views show: the defects of writing tasks that
the corpus (``test_corpus.py``) cannot express as one file with one error."""

from __future__ import annotations

import json
import re
from pathlib import Path
from types import SimpleNamespace

import doubles
import py_trees
import pytest
from _trace_double import ScriptedHand, sample_tree
from pydantic import Field
from typer.testing import CliRunner

import paperhand.session
from paperhand.behaviours.context import RunContext
from paperhand.behaviours.registry import specs
from paperhand.catalog import default_catalog
from paperhand.cli import app
from paperhand.params import Params, PointName
from paperhand.primitive_docs import describe_all, print_table
from paperhand.robots.registry import ROBOTS
from paperhand.run_command import EXIT
from paperhand.sheet import SheetSpec
from paperhand.tasks.compiler import compile_task
from paperhand.tasks.diagnostics import Mark, TaskFileError
from paperhand.tasks.library_check import validate_file
from paperhand.tasks.load import load_task
from paperhand.tasks.runner import run_tree
from paperhand.tasks.typed_values import parse_override
from paperhand.tasks.world_points import check_world_points, point_fields
from paperhand.tree_views import render_tree
from paperhand.views.video import VideoWriter

PARAMETRISED = """\
params:
  n: {type: integer, default: 2}
  speed: {type: number, default: 1.5}
steps:
  - do: t_work
    with: {duration_s: "${speed}"}
  - repeat: [{do: t_work}]
    count: "${n}"
"""


@pytest.fixture
def cli(monkeypatch):
    monkeypatch.setattr(paperhand.session, "default_catalog", doubles.double_catalog)
    runner = CliRunner()
    return lambda *args: runner.invoke(app, list(args))


@pytest.mark.parametrize("text", ["1e9", "2.5e-3", ".5", "-3", "7"])
def test_set_takes_every_yaml_or_json_number(text):
    assert parse_override("number", text) == float(text)


def test_set_booleans_are_only_true_and_false():
    assert parse_override("boolean", "true") is True
    assert parse_override("boolean", "yes") == "yes"


def test_a_bad_set_value_gives_one_error(write, load):
    path = write(PARAMETRISED)
    with pytest.raises(TaskFileError) as caught:
        load(path, {"n": "abc"})
    messages = [d.message for d in caught.value.diagnostics]
    assert messages == ["task parameter 'n' (--set n=abc): expected an integer, found the text "
                        "'abc'"]


def test_set_with_an_exponent_is_accepted(write, load):
    graph = load(write(PARAMETRISED), {"speed": "1e1"})
    assert graph.params["speed"] == 10.0


def test_a_failed_include_adds_no_unknown_macro_error(write, load):
    path = write('include: [missing.yaml]\nsteps: [{do: some_macro}]\n')
    with pytest.raises(TaskFileError) as caught:
        load(path)
    assert [d.message for d in caught.value.diagnostics] == [
        "included file not found: missing.yaml"]


def test_an_unknown_camera_on_the_command_line_is_invalid_input(tmp_path):
    context = RunContext(robot=ScriptedHand(), sheet=SheetSpec.square())
    outcome = run_tree(sample_tree(), context, 10.0, "sample",
                       [VideoWriter(tmp_path / "v.mp4", "side")])
    assert outcome.status == "INVALID" and "no camera 'side'" in outcome.reason
    assert EXIT[outcome.status] == 2


def test_run_refuses_a_non_empty_out_folder_unless_forced(cli, tmp_path, write):
    out = tmp_path / "out"
    out.mkdir()
    (out / "trace.jsonl").write_text("old\n")
    path = write("steps: [{do: t_work}]\n")
    result = cli("run", str(path), "--out", str(out))
    assert result.exit_code == 2
    assert "is not empty (trace.jsonl)" in result.output and "--force" in result.output
    assert (out / "trace.jsonl").exists()
    result = cli("run", str(path), "--out", str(out), "--force")
    assert not (out / "trace.jsonl").exists()
    assert json.loads((out / "result.json").read_text())["status"] == "ERROR"


def test_version():
    result = CliRunner().invoke(app, ["--version"])
    assert result.exit_code == 0 and result.output.startswith("paperhand ")


def test_validate_suggests_a_shipped_task_name():
    result = CliRunner().invoke(app, ["validate", "valey-fold"])
    assert result.exit_code == 2 and "did you mean 'valley-fold'?" in result.output


def test_dot_quotes_every_name_and_keeps_equal_names_apart(write, load):
    path = write("""\
        steps:
          - {do: t_work, name: "a: b"}
          - {do: t_work, name: "a: b"}
          - {do: t_work, name: 'say "hi"'}
        """)
    dot = render_tree(compile_task(load(path)), "dot")
    assert dot.count('[label="a: b"') == 2
    assert '[label="say \\"hi\\""' in dot
    edges = [line for line in dot.splitlines() if "->" in line]
    assert all(line.split(" -> ")[0] != line.split(" -> ")[1].rstrip(";") for line in edges)


def test_ascii_format_is_pure_ascii(write, load):
    path = write("""\
        steps:
          - repeat: [{do: t_work, name: "µ ≤ 3 → done"}]
            count: 2
        """)
    text = render_tree(compile_task(load(path)), "ascii")
    assert text.isascii()
    assert "x2" in text and "u <= 3 -> done" in text


def test_primitives_table_keeps_units_in_brackets():
    from rich.console import Console

    console = Console(record=True, width=400)
    print_table(console)
    text = console.export_text()
    assert "[mm]" in text and "[deg/s]" in text


def test_primitives_say_which_robots_implement_them():
    described = {entry["name"]: entry for entry in describe_all()}
    for name, spec in specs().items():
        robots = [r for r in ROBOTS if not spec.robots or r in spec.robots]
        assert described[name]["implemented_on"] == (robots if spec.implemented else [])
    turning_up = next(p for p in described["turning_up"]["params"] if p["name"] == "speed_deg_s")
    assert turning_up["unit"] == "deg/s"


def test_unimplemented_primitives_are_declared_by_their_behaviour():
    not_written = {n for n, s in specs().items() if not s.implemented}
    assert not_written == {n for n, s in specs().items()
                           if not getattr(s.behaviour, "implemented", True)}


def _readme_tour() -> tuple[str, str]:
    readme = (Path(__file__).parents[1] / "README.md").read_text(encoding="utf-8")
    tour = readme.split("## A five-minute tour", 1)[1]
    task = tour.split("```yaml\n", 1)[1].split("```", 1)[0]
    claim = re.search(r"`(my-fold\.yaml:\d+:\d+: error: [^`]+)`", tour)
    assert claim
    return task, claim[1]


def test_the_readme_tour_validates_and_its_typo_error_is_where_it_says(tmp_path, monkeypatch):
    task, claim = _readme_tour()
    monkeypatch.chdir(tmp_path)
    Path("my-fold.yaml").write_text(task, encoding="utf-8")
    assert validate_file(Path("my-fold.yaml"), default_catalog()) == "task"
    assert load_task(Path("my-fold.yaml"), default_catalog()).timeout_s >= 145
    Path("my-fold.yaml").write_text(task.replace("do: valley_fold", "do: valey_fold"))
    with pytest.raises(TaskFileError) as caught:
        validate_file(Path("my-fold.yaml"), default_catalog())
    assert [str(d).splitlines()[0] for d in caught.value.diagnostics] == [claim]


def test_world_parameters_that_name_points_are_read_from_the_model():
    class Params_(Params):
        pair: tuple[PointName, PointName] = ("X", "Y")
        many: list[PointName] = Field(default_factory=list)
        label: str = "Z"
        count: int = 1

    assert dict(point_fields(Params_)) == {"pair": ["X", "Y"], "many": None}
    found: list[str] = []
    check_world_points(Params_, {}, {"X", "P"}, "w", Mark("t.yaml", 4, 1),
                       lambda d: found.append(f"{d.mark}: {d.message}"))
    assert found == ["t.yaml:4:1: world 'w': parameter 'pair' defaults to [X, Y], but the sheet "
                     "has no point 'Y'"]


def test_run_timeout_bounds_any_task_and_names_what_was_running(tmp_path):
    result = CliRunner().invoke(app, ["run", "sheet-separation", "--timeout", "0.05",
                                      "--out", str(tmp_path / "out")])
    assert result.exit_code == 1, result.output
    written = json.loads((tmp_path / "out" / "result.json").read_text())
    assert written["reason"].startswith("task timeout_s of 0.05 s reached while running feed")


def test_a_camera_the_robot_lacks_is_exit_2_before_the_run(tmp_path):
    result = CliRunner().invoke(app, ["run", "sheet-separation", "--timeout", "0.05",
                                      "--video", str(tmp_path / "v.mp4"), "--video-camera",
                                      "side", "--out", str(tmp_path / "out")])
    assert result.exit_code == 2, result.output
    written = json.loads((tmp_path / "out" / "result.json").read_text())
    assert written["status"] == "INVALID" and "no camera 'side'" in written["reason"]
    assert written["sim_time_s"] == 0.0


def invoke(*args: str):
    return CliRunner().invoke(app, list(args))


def test_macros_lists_shipped_and_included_macros_with_parameters(tmp_path):
    library = tmp_path / "mine.yaml"
    library.write_text("schema: paperhand/library@1\nmacros:\n  lift:\n    doc: raise it\n"
                       "    params: {p: {type: point}}\n    steps: [{do: turning_up, with: "
                       "{bring: \"${p}\", onto: A}}]\n")
    task = tmp_path / "task.yaml"
    task.write_text("schema: paperhand/task@1\ninclude: [mine.yaml]\n")
    result = invoke("macros", str(task), "--format", "json")
    assert result.exit_code == 0, result.output
    entries = {e["name"]: e for e in json.loads(result.output)}
    assert entries["lift"]["params"] == [{"name": "p", "type": "point", "default": None,
                                          "doc": ""}]
    assert {"valley_fold", "two_valley_folds", "squash"} <= set(entries)
    assert "valley_fold(bring: point, onto: point" in invoke("macros").output


def test_worlds_lists_parameters():
    result = invoke("worlds", "--format", "json")
    worlds = {w["name"]: w for w in json.loads(result.output)}
    assert worlds["origami-table"]["robot"] == "dual-arm"
    assert any(p["name"] == "fold" for p in worlds["origami-table"]["params"])


def test_show_prints_a_shipped_task_and_suggests_a_name():
    assert invoke("show", "valley-fold").output.startswith("schema: paperhand/task@1")
    result = invoke("show", "valey-fold")
    assert result.exit_code == 2 and "did you mean 'valley-fold'?" in result.output


def test_primitives_of_one_name():
    entries = json.loads(invoke("primitives", "turning_up", "--format", "json").output)
    assert [e["name"] for e in entries] == ["turning_up"]
    assert "did you mean 'turning_up'?" in invoke("primitives", "turnig_up").output


def test_json_forms_of_validate_tasks_and_tree():
    result = invoke("validate", "--format", "json", "valley-fold",
                    str(Path(__file__).parent / "corpus" / "point_case.yaml"))
    assert result.exit_code == 2
    ok, bad = json.loads(result.output)
    assert ok["ok"] and ok["kind"] == "task"
    assert [(e["line"], e["col"]) for e in bad["errors"]] == [(16, 19)]
    names = [t["name"] for t in json.loads(invoke("tasks", "--format", "json").output)]
    assert "valley-fold" in names
    tree = json.loads(invoke("tree", "valley-fold", "--format", "json").output)
    assert tree["name"] == "valley-fold" and tree["children"]


def test_tree_shows_parameters_and_bounds_and_folds_macro_calls():
    text = invoke("tree", "valley-fold").output
    assert "valley_fold[C→A] / apply_fold  (bring=C, onto=A, press_force_n=3)" in text
    folded = invoke("tree", "valley-fold", "--collapse").output
    assert "valley_fold[C→A]  [5 nodes folded]" in folded and "apply_fold" not in folded
    shallow = invoke("tree", "sheet-separation", "--depth", "2").output.splitlines()
    assert shallow[2].strip().startswith("{⟳} separate sheets  (at most 100)  [")
    assert len(shallow) == 5


def test_set_of_an_undeclared_parameter_says_how_to_declare_it(write, load):
    with pytest.raises(TaskFileError) as caught:
        load(write("steps: [{do: t_work}]\n"), {"timeout_s": "15"})
    (diagnostic,) = caught.value.diagnostics
    assert diagnostic.message == "--set timeout_s=...: the task has no parameter 'timeout_s'"
    assert "params: {timeout_s: {type: number" in diagnostic.hint
    assert '"${timeout_s}"' in diagnostic.hint


def test_replay_and_plot_refuse_a_trace_of_another_run(tmp_path):
    from _trace_double import run as run_double

    from paperhand.trace.writer import TraceWriter
    from paperhand.views.plots import plot_run
    from paperhand.views.replay import write_report

    run_double(sample_tree(), ScriptedHand(), [TraceWriter(tmp_path, frame_rate_hz=0)])
    (tmp_path / "result.json").write_text(json.dumps({"status": "FAILURE"}))
    with pytest.raises(ValueError, match="belongs to another run"):
        write_report(tmp_path)
    with pytest.raises(ValueError, match="belongs to another run"):
        plot_run(tmp_path)
    (tmp_path / "result.json").write_text(json.dumps({"status": "SUCCESS"}))
    assert write_report(tmp_path).is_file()


def test_first_failure_of_a_run_that_timed_out_is_where_its_timeout_stopped_it():
    from paperhand.views.replay import first_failure

    timed = SimpleNamespace(result={"status": "FAILURE", "reason": "task timeout_s reached"},
                            ticks=100)
    stopped = [{"tick": 40, "kind": "started"}, {"tick": 99, "kind": "stopped"}]
    assert first_failure(timed, stopped) == 99
    assert first_failure(timed, []) == 99
    assert first_failure(timed, [{"tick": 7, "kind": "failed"}, *stopped]) == 7
    timed.result = {"status": "SUCCESS"}
    assert first_failure(timed, stopped) is None


def test_replay_lists_a_childs_end_before_its_parents_in_the_same_tick(tmp_path):
    from _trace_double import Blocked, BlockedParams
    from _trace_double import run as run_double

    from paperhand.behaviours.sim_timeout import SimTimeout
    from paperhand.trace.reader import read_trace
    from paperhand.trace.writer import TraceWriter
    from paperhand.views.replay import _events

    root = SimTimeout("bound", Blocked("blocked", BlockedParams(after_s=10.0)), 0.05)
    run_double(py_trees.trees.BehaviourTree(root), ScriptedHand(),
               [TraceWriter(tmp_path, frame_rate_hz=0)])
    events = _events(read_trace(tmp_path))
    last_tick = max(e["tick"] for e in events)
    at_end = [e["node"] for e in events if e["tick"] == last_tick]
    assert at_end.index("blocked") < at_end.index("bound"), events


def test_a_guard_that_runs_again_drops_the_reason_it_broke_before():
    from py_trees.behaviours import Running, StatusQueue
    from py_trees.common import Status

    from paperhand.behaviours.guard import Guard

    condition = StatusQueue("cond", [Status.FAILURE], eventually=Status.SUCCESS)
    guard = Guard("guarded", condition, Running("body"))
    guard.tick_once()
    assert guard.status == Status.FAILURE and guard.feedback_message.startswith("guard broke")
    guard.tick_once()
    assert guard.status == Status.RUNNING and "guard broke" not in guard.feedback_message
