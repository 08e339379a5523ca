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
