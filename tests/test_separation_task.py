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
def test_the_fast_routine_separates_seed_9_singly():
    """Seed 9 of the §6.2 routine ended SUCCESS with 4 singles and a '5-card bundle' by ground
    truth: cards levered off the face by a return, two falling off the floor, three tipped and
    counted out though they stood up again. Now its seven cards leave one by one."""
    result = run(TASKS[1], seed=9)
    assert result["status"] == "SUCCESS", result["reason"]
    truth = result["truth"]
    assert truth["success"] is True
    assert truth["sheets_separated"] == 7 and truth["double_feeds"] == 0, truth["bundles"]
