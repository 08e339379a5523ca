"""``result.json`` keeps the simulator's ground truth (``truth``) apart from what the robot
measured (``measured``); ``truth.success`` judges the task's success conditions by ground truth;
behaviours are handed the HandArm interface only."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import doubles
import numpy as np
import pytest
from pydantic import ValidationError

import paperhand.session
from paperhand.behaviours.registry import specs
from paperhand.params import Params, names_points, point_fields
from paperhand.robots.interface import HandArm
from paperhand.robots.interface_only import InterfaceOnly
from paperhand.session import run, truth_success
from paperhand.sheet import SheetSpec
from paperhand.tasks.diagnostics import Mark
from paperhand.tasks.graph import ConditionIR
from paperhand.tasks.runner import RunOutcome
from paperhand.world.base import WORLDS, SimWorld, WorldParamError, WorldSpec
from paperhand.world.origami import OrigamiParams, build

MARK = Mark("task.yaml", 1, 1)


class VerdictWorld(SimWorld):
    """A world whose ground truth holds for some ``t_flag`` names and not for others."""

    def __init__(self, verdicts: dict[str, bool | None]) -> None:
        self.verdicts = verdicts
        self._robot = doubles.ScriptedHandArm()

    @property
    def robot(self) -> HandArm:
        return self._robot

    def metrics(self) -> dict[str, Any]:
        return {"cards_out": 2}

    def truth_check(self, condition: str, params: Params) -> bool | None:
        return self.verdicts.get(params.model_dump()["flag"]) if condition == "t_flag" else None


def _leaf(flag: str) -> ConditionIR:
    spec = specs()["t_flag"]
    return ConditionIR("leaf", flag, MARK, spec, spec.params(flag=flag))


def _node(kind: str, *children: ConditionIR) -> ConditionIR:
    return ConditionIR(kind, kind, MARK, children=children)  # type: ignore[arg-type]


def test_truth_success_judges_each_condition_by_ground_truth():
    world = VerdictWorld({"yes": True, "no": False, "unknown": None})
    yes, no, unknown = _leaf("yes"), _leaf("no"), _leaf("unknown")
    assert truth_success(world, []) is None
    assert truth_success(world, [yes]) is True
    assert truth_success(world, [yes, no]) is False
    assert truth_success(world, [yes, unknown]) is None
    assert truth_success(world, [no, unknown]) is False
    assert truth_success(world, [_node("not", no)]) is True
    assert truth_success(world, [_node("not", unknown)]) is None
    assert truth_success(world, [_node("any", no, yes)]) is True
    assert truth_success(world, [_node("any", no, unknown)]) is None
    assert truth_success(world, [_node("all", yes, _node("any", no, no))]) is False


def test_a_run_writes_truth_and_measured_apart_and_hands_behaviours_the_interface(
    monkeypatch, tmp_path: Path
):
    world = VerdictWorld({"done": True})
    seen: dict[str, Any] = {}

    def fake_run_tree(tree, context, timeout_s, name, watchers):
        seen["robot"] = context.robot
        context.signal("sheets_seen", 2)
        return RunOutcome("SUCCESS", "scripted", 0.5, 0.01, 50)

    monkeypatch.setattr(paperhand.session, "default_catalog", doubles.double_catalog)
    monkeypatch.setattr(paperhand.session, "run_tree", fake_run_tree)
    monkeypatch.setitem(WORLDS, "test-table", WorldSpec(
        "test-table", doubles.ROBOT, doubles.TableParams, "test", lambda p, s, seed: world))
    task = tmp_path / "task.yaml"
    task.write_text(
        "schema: paperhand/task@1\nname: t\nrobot: test-double\nworld: {name: test-table}\n"
        "sheet: {size_mm: [100, 100]}\n"
        "steps: [{do: t_work}]\nsuccess: [{t_flag: done}]\n"
    )
    result = run(str(task), seed=1)
    assert result["status"] == "SUCCESS", result["reason"]
    assert result["truth"] == {"success": True, "cards_out": 2}
    assert result["measured"] == {"sheets_seen": 2.0}
    assert "metrics" not in result
    robot = seen["robot"]
    assert isinstance(robot, InterfaceOnly)
    for backend_only in ("model", "data", "state", "log"):
        assert not hasattr(robot, backend_only)
    assert robot.time_s == world.robot.time_s and robot.describe() == world.robot.describe()


def test_interface_only_has_exactly_the_interface():
    public = {n for n in dir(InterfaceOnly(doubles.ScriptedHandArm())) if not n.startswith("_")}
    assert public == {n for n in dir(HandArm) if not n.startswith("_")}


def _origami(sheet: SheetSpec | None = None, fold=("C", "A")):
    return build(OrigamiParams(mesh_spacing_mm=25, fold=fold), sheet or SheetSpec.square(), seed=2)


def test_fold_is_required_and_declared_a_list_of_points():
    with pytest.raises(ValidationError, match="fold"):
        OrigamiParams()
    assert names_points(OrigamiParams.model_json_schema()["properties"]["fold"])
    assert list(point_fields(OrigamiParams(fold=("C", "A")))) == [("fold", ["C", "A"])]


def test_a_fold_naming_an_unknown_point_is_refused_when_the_world_is_built():
    with pytest.raises(WorldParamError, match=r"'fold' names point 'E'.*A, B, C, D"):
        _origami(fold=("C", "E"))
    with pytest.raises(WorldParamError, match="twice"):
        _origami(fold=("C", "C"))


def test_a_task_whose_fold_names_an_unknown_point_is_invalid(tmp_path: Path):
    task = tmp_path / "fold.yaml"
    task.write_text(
        "schema: paperhand/task@1\nname: bad-fold\nrobot: dual-arm\n"
        "world: {name: origami-table, with: {fold: [C, E]}}\n"
        "sheet: {size_mm: [150, 150], points: {A: [0, 0], B: [150, 0], C: [150, 150], "
        "D: [0, 150]}, markers: {A: orange, C: yellow}}\n"
        "steps: [{do: initial_positioning, with: {bring: C, onto: A}}]\n"
    )
    result = run(str(task), seed=1)
    assert result["status"] == "INVALID"
    assert "fold.yaml:4:" in result["reason"] and "names unknown point 'E'" in result["reason"]


def test_coincide_by_ground_truth():
    world = _origami()
    try:
        coincide = specs()["coincide"].params
        apart_mm = np.linalg.norm(world.point_position("C") - world.point_position("A")) * 1000
        assert world.truth_check("coincide", coincide(points=("C", "A"), within_mm=5)) is False
        wide = coincide(points=("C", "A"), within_mm=apart_mm + 1, in_plane=False)
        assert world.truth_check("coincide", wide) is True
        assert world.truth_check("top_sheet_separated", coincide(points=("C", "A"))) is None
    finally:
        world.close()
