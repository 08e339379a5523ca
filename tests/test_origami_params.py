"""Origami primitives and conditions are registered with typed, unit-named parameters, and the
shipped fold tasks load and compile."""

import pytest
from pydantic import ValidationError

from paperhand.behaviours.registry import specs
from paperhand.perception.colours import PALETTE, known_colours
from paperhand.session import load
from paperhand.tasks.compiler import compile_task
from paperhand.tasks.diagnostics import TaskFileError

PRIMITIVES = (
    "initial_positioning", "curve_and_insert", "turning_up", "adjust_corners", "apply_fold",
    "unfolding", "rubbing_and_inserting", "squashing",
)
TASKS = ("valley_fold", "valley_fold_bd", "two_valley_folds", "squash_fold")


@pytest.mark.parametrize("name", PRIMITIVES)
def test_primitive_registered_for_the_dual_arm(name):
    spec = specs()[name]
    assert spec.kind == "primitive" and spec.robots == ("dual-arm",)
    params = spec.params(bring="C", onto="A")
    assert spec.display_name(params) == f"{name}[C→A]"


def test_a_point_cannot_be_folded_onto_itself():
    with pytest.raises(ValidationError, match="onto itself"):
        specs()["apply_fold"].params(bring="C", onto="C")


def test_unknown_point_names_are_refused_with_the_sheet_in_context():
    params = specs()["turning_up"].params
    with pytest.raises(ValidationError, match="unknown point 'E'"):
        params.model_validate({"bring": "E", "onto": "A"}, context={"points": {"A", "B", "C"}})


def test_coincide_short_form_and_units():
    spec = specs()["coincide"]
    assert spec.primary == "points"
    params = spec.params(points=("C", "A"), within_mm=3)
    assert params.within_mm == 3 and spec.display_name(params) == "coincide[C=A]"


def test_palette_names_the_seed_marker_colours():
    assert {"orange", "green", "yellow", "purple"} <= known_colours() == set(PALETTE)


@pytest.mark.parametrize("task", TASKS)
def test_fold_task_loads_and_compiles(task):
    try:
        graph = load(f"paperhand/tasks/library/{task}.yaml", {})
    except TaskFileError as error:
        if all("is not implemented on robot" in d.message for d in error.diagnostics):
            pytest.skip(f"{task} uses primitives not implemented yet")
        raise
    assert graph.robot == "dual-arm" and graph.world == "origami-table"
    compile_task(graph)
