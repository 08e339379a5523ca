from __future__ import annotations

import sys
import textwrap
from collections.abc import Callable
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))

import doubles

from paperhand.tasks.graph import TaskGraph
from paperhand.tasks.load import load_task

HEADER = """\
schema: paperhand/task@1
name: demo
robot: test-double
world: {name: test-table}
sheet:
  size_mm: [150, 150]
  corners: {A: [0, 0], B: [150, 0], C: [150, 150], D: [0, 150]}
  markers: {A: orange, B: green, C: yellow, D: purple}
"""
"""Eight lines: a task's own lines start at line 9."""


@pytest.fixture
def write(tmp_path: Path) -> Callable[..., Path]:
    def write_file(text: str, name: str = "task.yaml", header: bool = True) -> Path:
        path = tmp_path / name
        body = textwrap.dedent(text)
        path.write_text((HEADER if header else "") + body, encoding="utf-8")
        return path

    return write_file


@pytest.fixture
def load() -> Callable[[Path], TaskGraph]:
    def load_path(path: Path, overrides: dict[str, str] | None = None) -> TaskGraph:
        return load_task(path, doubles.double_catalog(), overrides)

    return load_path


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption("--episodes", action="store_true",
                     help="also run whole origami episodes (about 20 min of a core each)")


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """Whole origami episodes run only with ``--episodes`` (``.ci/run`` runs them after the
    unit tests), so the unit-test suite stays within minutes."""
    if config.getoption("--episodes"):
        return
    skip = pytest.mark.skip(reason="a whole origami episode: run with --episodes")
    for item in items:
        if "episode" in item.keywords:
            item.add_marker(skip)
