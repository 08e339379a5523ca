"""The shipped separation tasks load, compile, and (slow) separate a card end to end."""

import pytest

from paperhand.session import load, run
from paperhand.tasks.compiler import compile_task

TASKS = (
    "paperhand/tasks/library/sheet_separation.yaml",
    "paperhand/tasks/library/sheet_separation_fast.yaml",
)


@pytest.mark.parametrize("task", TASKS)
def test_task_compiles(task):
    graph = load(task, {})
    assert graph.robot == "senoo-hand" and graph.world == "card-stack"
    assert graph.sheet.count == 20
    compile_task(graph)


@pytest.mark.slow
def test_one_card_separated_singly_by_the_yaml_routine():
    result = run(TASKS[0], seed=3, overrides={"sheets": "1"})
    assert result["status"] == "SUCCESS", result["reason"]
    truth, measured = result["truth"], result["measured"]
    assert truth["success"] is True
    assert truth["sheets_separated"] == 1
    assert truth["double_feeds"] == 0
    assert measured["feed_ops"] >= 3
    assert measured["sheets_seen_separated"] == 1
    assert "sheets_separated" not in measured and "feed_ops" not in truth


@pytest.mark.slow
def test_the_fast_routine_does_not_return_the_sheet_after_one_leaving():
    """Seed 9: the 4th card is past x_sep, dropping, when the 5th passes x_thd. Counted as an
    overlap, that started a return stroke on the 5th card, now the top one with nothing in
    front of its edge: the return tip hooked the edge and levered it and the cards behind off
    the face (ERROR: they tumbled over one another). A sheet leaving past x_sep is not an
    overlap."""
    result = run(TASKS[1], seed=9)
    assert result["status"] == "SUCCESS", result["reason"]
    truth = result["truth"]
    assert truth["sheets_separated"] == 7 and truth["double_feeds"] == 0, truth["bundles"]
