"""`paperhand batch`, `table` and `plot` on batch folders, without running trials: refusals
name the fix and exit 2, and tables and figures come from the rows in the folder."""

from __future__ import annotations

import json
import shutil
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from paperhand.batching.command import new_plan
from paperhand.batching.folder import BatchFolder
from paperhand.batching.provenance import source_version
from paperhand.cli import app

SHIPPED = Path(__file__).parents[1] / "paperhand" / "tasks" / "library" / "sheet_separation.yaml"


def invoke(*args: str):
    return CliRunner().invoke(app, list(args))


def separation_row(seed: int, status: str, separated: int, mu: float) -> dict:
    return {"task": "sheet-separation", "seed": seed, "status": status, "params": {"sheets": 2},
            "metrics": {"sheets_separated": separated, "sheets_seen_separated": 2.0,
                        "double_feeds": 0, "frictions": [mu, mu + 0.05]}}


@pytest.fixture
def batch_dir(tmp_path: Path) -> Path:
    directory = tmp_path / "batch"
    folder = BatchFolder(directory)
    directory.mkdir()
    rows = [separation_row(1, "ERROR", 0, 0.3), separation_row(1, "SUCCESS", 2, 0.3),
            separation_row(2, "SUCCESS", 1, 0.4), separation_row(3, "FAILURE", 1, 0.5)]
    for row in rows:
        folder.append_row(row)
    return directory


def _started_batch(tmp_path: Path, task_file: Path) -> Path:
    directory = tmp_path / "started"
    plan = new_plan(str(task_file), [1, 2], {"sheets": "1"}, False)
    plan["runs"] = [{**source_version(), "engine": {"name": "local"}}]
    BatchFolder(directory).write_plan(plan)
    return directory


def test_table_uses_the_latest_row_of_each_seed(batch_dir):
    result = invoke("table", str(batch_dir))
    assert result.exit_code == 0, result.output
    assert "| 3 | 2 | 67 % |" in result.output
    assert "1 false successes" in result.output
    as_json = json.loads(invoke("table", str(batch_dir), "--format", "json").output)
    assert as_json["statuses"] == {"SUCCESS": 2, "FAILURE": 1}


def test_table_refuses_an_unknown_format_and_a_folder_without_rows(batch_dir, tmp_path):
    result = invoke("table", str(batch_dir), "--format", "xml")
    assert result.exit_code == 2 and "choose markdown, csv, json" in result.output
    result = invoke("table", str(tmp_path))
    assert result.exit_code == 2 and "paperhand batch" in result.output


def test_plot_on_a_batch_folder_draws_the_distribution_and_the_parameters(batch_dir):
    result = invoke("plot", str(batch_dir))
    assert result.exit_code == 0, result.output
    names = sorted(path.name for path in (batch_dir / "plots").iterdir())
    assert names == ["error_distribution.png", "success_vs_params.png"]


def test_ray_engine_without_ray_says_what_to_install(monkeypatch, tmp_path):
    monkeypatch.setitem(sys.modules, "ray", None)
    result = invoke("batch", "sheet-separation", "--engine", "ray", "--out", str(tmp_path / "b"))
    assert result.exit_code == 2
    assert "pip install 'paperhand[cluster]'" in result.output
    assert not (tmp_path / "b").exists()


def test_resume_refuses_another_commit_unless_allowed_to_mix(tmp_path):
    directory = _started_batch(tmp_path, SHIPPED)
    plan = json.loads((directory / "batch.json").read_text())
    plan["runs"][0]["commit"] = "0" * 40
    (directory / "batch.json").write_text(json.dumps(plan))
    result = invoke("batch", "--resume", str(directory))
    assert result.exit_code == 2
    assert "started on commit 0000000000000000000000000000000000000000" in result.output
    assert "--allow-mixed" in result.output


def test_resume_refuses_a_changed_task_file(tmp_path):
    task_file = tmp_path / "task.yaml"
    shutil.copy(SHIPPED, task_file)
    directory = _started_batch(tmp_path, task_file)
    task_file.write_text(task_file.read_text().replace("default: 0.35", "default: 0.4"))
    result = invoke("batch", "--resume", str(directory))
    assert result.exit_code == 2 and "changed since the batch started" in result.output


@pytest.mark.parametrize(("args", "message"), [
    (["--resume", "{dir}", "sheet-separation"], "leave out TASK and --out"),
    (["sheet-separation", "--out", "{dir}"], "already holds a batch"),
    (["--resume", "{missing}"], "holds no batch"),
    ([], "give a TASK"),
    (["sheet-separation", "--address", "x:1", "--out", "{missing}"], "--address is for --engine ray"),
])
def test_batch_argument_mistakes_exit_2_with_the_fix(tmp_path, args, message):
    directory = _started_batch(tmp_path, SHIPPED)
    filled = [a.format(dir=directory, missing=tmp_path / "none") for a in args]
    result = invoke("batch", *filled)
    assert result.exit_code == 2, result.output
    assert message in result.output


def test_results_page_names_the_commit_and_command_and_refuses_mixed_versions(tmp_path):
    from paperhand.batching.results_page import NotOneVersion, results_page
    from paperhand.batching.runner import summarise

    directory = _started_batch(tmp_path, SHIPPED)
    folder = BatchFolder(directory)
    plan = folder.read_plan()
    plan["runs"][0]["dirty"] = False
    folder.write_plan(plan)
    folder.append_row(separation_row(1, "SUCCESS", 2, 0.3))
    folder.write_summary(summarise(folder.rows(), plan, interrupted=False))
    page = results_page([directory], Path("docs/results.md"))
    assert f"commit `{plan['runs'][0]['commit']}`" in page
    assert f"--trials 2 --first-seed 1 --set sheets=1 --out {directory}" in page
    assert "| 1 | 1 | 100 % |" in page
    plan["runs"].append({**plan["runs"][0], "commit": "1" * 40})
    folder.write_summary(summarise(folder.rows(), plan, interrupted=False))
    with pytest.raises(NotOneVersion, match="not run on one clean commit"):
        results_page([directory], Path("docs/results.md"))


def test_a_folder_runs_one_batch_at_a_time(tmp_path):
    directory = _started_batch(tmp_path, SHIPPED)
    with BatchFolder(directory).locked():
        result = invoke("batch", "--resume", str(directory))
    assert result.exit_code == 2 and "another paperhand batch is running" in result.output
