"""The command line end to end: exit codes, messages on stderr, no tracebacks."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import doubles
import pytest
from typer.testing import CliRunner

import paperhand.session
from paperhand.behaviours.registry import specs
from paperhand.cli import app
from paperhand.tasks.load import LIBRARY_DIR

SHIPPED = sorted(LIBRARY_DIR.glob("*.yaml"))


def paperhand_cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "paperhand.cli", *args], capture_output=True,
                          text=True, timeout=120)


@pytest.fixture
def cli(monkeypatch):
    monkeypatch.setattr(paperhand.session, "default_catalog", doubles.double_catalog)
    runner = CliRunner()

    def invoke(*args: str):
        return runner.invoke(app, list(args))

    return invoke


UNFINISHED = re.compile(r"error: primitive '(\w+)' is not implemented on robot '[\w-]+' yet")


def unfinished_primitives(stderr: str) -> set[str]:
    return set(UNFINISHED.findall(stderr))


def test_shipped_files_validate_except_for_primitives_not_implemented_yet():
    done = paperhand_cli("validate", *map(str, SHIPPED))
    errors = [line for line in done.stderr.splitlines() if ": error: " in line]
    assert all(UNFINISHED.search(line) for line in errors), done.stderr
    not_written = {n for n, s in specs().items() if not s.implemented}
    assert unfinished_primitives(done.stderr) <= not_written
    failing = len({line.split(":", 1)[0] for line in errors})
    assert done.stdout.count(": ok (") == len(SHIPPED) - failing
    assert done.returncode == (2 if errors else 0)


def test_validate_takes_shipped_task_names_like_run():
    done = paperhand_cli("validate", "valley-fold", "two_valley_folds", "no-such-fold")
    assert done.returncode == 2
    assert "valley-fold: ok (task)" in done.stdout
    assert "two_valley_folds: ok (task)" in done.stdout
    assert "no-such-fold" in done.stderr and "Traceback" not in done.stderr


def test_validate_reports_every_problem_without_a_traceback(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("schema: paperhand/task@1\nname: Bad Name\nrobot: dual-arm\nrobot: dual-arm\n")
    done = paperhand_cli("validate", str(bad))
    assert done.returncode == 2
    assert f"{bad}:4:1: error: duplicate key 'robot'" in done.stderr
    assert "Traceback" not in done.stderr


def test_validate_a_semantically_wrong_task(tmp_path):
    source = (LIBRARY_DIR / "valley_fold.yaml").read_text()
    bad = tmp_path / "typo.yaml"
    bad.write_text(source.replace("do: valley_fold", "do: valey_fold", 1), encoding="utf-8")
    done = paperhand_cli("validate", str(bad))
    assert done.returncode == 2
    assert "did you mean 'valley_fold'?" in done.stderr
    assert "Traceback" not in done.stderr


@pytest.mark.parametrize("name", ["valley-fold", "sheet-separation", "squash-fold",
                                  "two-valley-folds"])
def test_tree_of_shipped_tasks(name):
    if not any(p.stem == name.replace("-", "_") for p in SHIPPED):
        pytest.skip(f"{name} is not shipped yet")
    done = paperhand_cli("tree", name)
    if unfinished_primitives(done.stderr):
        pytest.skip(f"{name} uses primitives not implemented yet")
    assert done.returncode == 0, done.stderr
    assert name in done.stdout.splitlines()[0]


def test_tree_formats(cli, tmp_path, write):
    path = write("steps: [{do: t_work, retry: 1}]\n")
    result = cli("tree", str(path), "--format", "ascii")
    assert result.exit_code == 0, result.output
    assert "retry x1" in result.output and "t_work[work]" in result.output
    result = cli("tree", str(path), "--format", "dot", "-o", str(tmp_path / "t.dot"))
    assert result.exit_code == 0
    assert (tmp_path / "t.dot").read_text().startswith("digraph")
    result = cli("tree", str(path), "--format", "jpeg")
    assert result.exit_code == 2
    assert "unknown format 'jpeg'" in result.output


def test_primitives_json_lists_parameters_with_units():
    done = paperhand_cli("primitives", "--format", "json")
    assert done.returncode == 0, done.stderr
    entries = {e["name"]: e for e in json.loads(done.stdout)}
    for name in ("initial_positioning", "curve_and_insert", "turning_up", "adjust_corners",
                 "apply_fold", "unfolding", "rubbing_and_inserting", "squashing", "feed",
                 "return", "coincide"):
        assert name in entries, name
    assert all({"name", "type", "unit", "default", "doc"} <= set(p) for e in entries.values()
               for p in e["params"])


def test_schema_is_json_schema_covering_primitives():
    done = paperhand_cli("schema")
    assert done.returncode == 0
    schema = json.loads(done.stdout)
    assert schema["$schema"].endswith("2020-12/schema")
    steps = schema["$defs"]["node"]["anyOf"]
    assert any(v.get("properties", {}).get("do", {}).get("const") == "feed" for v in steps)


def test_run_without_world_or_with_invalid_file(cli, tmp_path, write):
    path = write("steps: [{do: t_work}]\n")
    result = cli("run", str(path), "--out", str(tmp_path / "out"))
    assert result.exit_code == 3
    written = json.loads((tmp_path / "out" / "result.json").read_text())
    assert written["status"] == "ERROR"
    assert "no world 'test-table' is implemented" in written["reason"]
    bad = write("steps: [{do: t_wrk}]\n", name="bad.yaml")
    result = cli("run", str(bad), "--out", str(tmp_path / "bad"))
    assert result.exit_code == 2
    written = json.loads((tmp_path / "bad" / "result.json").read_text())
    assert written["status"] == "INVALID" and "t_wrk" in written["reason"]
    assert set(written) >= {"task", "status", "reason", "seed", "sim_time_s", "wall_time_s",
                            "truth", "measured"}
    assert "metrics" not in written


def test_unknown_task_name():
    done = paperhand_cli("run", "no-such-task")
    assert done.returncode == 2
    assert "no task file 'no-such-task'" in done.stderr
    assert "Traceback" not in done.stderr


def test_every_command_has_help_with_an_example():
    for command in ("validate", "tree", "primitives", "schema", "run", "batch", "table", "replay",
                    "plot", "macros", "worlds", "show"):
        done = paperhand_cli(command, "--help")
        assert done.returncode == 0, command
        assert "Example: paperhand" in " ".join(done.stdout.split()), command


def test_package_sets_egl_without_a_display(tmp_path):
    code = "import os; os.environ.pop('MUJOCO_GL', None); import paperhand; print(os.environ['MUJOCO_GL'])"
    env = {k: v for k, v in __import__("os").environ.items() if k not in ("DISPLAY", "MUJOCO_GL")}
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert done.stdout.strip() == "egl"


def test_shipped_library_is_in_the_package():
    assert (Path(paperhand.session.__file__).parent / "tasks" / "library").is_dir()


def test_svg_without_graphviz_says_what_to_install(cli, write, monkeypatch):
    import shutil

    monkeypatch.setattr(shutil, "which", lambda name: None)
    result = cli("tree", str(write("steps: [{do: t_work}]\n")), "--format", "svg", "-o", "x.svg")
    assert result.exit_code == 2
    assert "needs Graphviz's `dot`" in result.output and "apt-get install graphviz" in result.output
