"""Fuzzing the loader: whatever the input, it returns a value or raises TaskFileError, quickly."""

from __future__ import annotations

import re
import signal
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from paperhand.tasks.diagnostics import Mark, TaskFileError
from paperhand.tasks.source import YMap, YSeq, load_file, load_text

F = "fuzz.yaml"
SECONDS_PER_EXAMPLE = 5

TASK = """\
schema: paperhand/task@1
name: valley-fold   # a comment
robot: dual-arm
world: {name: table, with: {friction: 0.6}}
sheet:
  size_mm: [150, 150]
  points:
    A: [0, 0]
    C: [150, 150]
    M: {between: [A, C], t: 0.25}
params:
  force: {type: number, default: 3.0}
steps:
  - do: valley_fold
    with: {bring: C, onto: A, press_force_n: "${force}"}
    retry: 2
  - repeat:
      - do: press
    until: {coincide: [C, A], within_mm: 5}
  - check: {not: {any: [flat, torn]}}
success: [folded]
text: |
  several
  lines
anchor: &a [1, 2]
alias: *a
"""

YAML_CHARS = ":-?[]{},#&*!|>'\"%@`~ \t\n\r\\.0123456789abexyzAC_$"


class Hung(Exception):
    pass


@contextmanager
def time_limit(seconds: int) -> Iterator[None]:
    """Turn a hang into a test failure instead of a stuck run."""

    def alarm(_signum: int, _frame: Any) -> None:
        raise Hung(f"loading took more than {seconds} s")

    previous = signal.signal(signal.SIGALRM, alarm)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)


def check_mark(mark: Mark, lines: list[str], filename: str) -> None:
    assert mark.file == filename
    assert 1 <= mark.line <= len(lines) + 1, mark
    width = len(lines[mark.line - 1]) if mark.line <= len(lines) else 0
    assert 1 <= mark.col <= width + 2, mark


def check_value(value: Any, lines: list[str], filename: str) -> None:
    """A loaded value is made of YMap/YSeq/plain scalars, each part with a mark in the text."""
    if isinstance(value, YMap):
        check_mark(value.mark, lines, filename)
        assert set(value.key_marks) == set(value) == set(value.value_marks)
        for key, item in value.items():
            assert isinstance(key, str)
            check_mark(value.key_marks[key], lines, filename)
            check_mark(value.value_marks[key], lines, filename)
            check_value(item, lines, filename)
    elif isinstance(value, YSeq):
        check_mark(value.mark, lines, filename)
        assert len(value.item_marks) == len(value)
        for item, mark in zip(value, value.item_marks, strict=True):
            check_mark(mark, lines, filename)
            check_value(item, lines, filename)
    else:
        assert value is None or isinstance(value, (str, int, float, bool)), type(value)


def load_safely(text: str) -> Any | None:
    """Load ``text``; only TaskFileError may escape, and its marks must lie in the text."""
    lines = text.splitlines() or [""]
    try:
        with time_limit(SECONDS_PER_EXAMPLE):
            value = load_text(text, F)
    except TaskFileError as error:
        assert error.diagnostics
        for diagnostic in error.diagnostics:
            assert diagnostic.message
            assert diagnostic.mark.line >= 1 and diagnostic.mark.col >= 1
            assert diagnostic.mark.file == F
        return None
    check_value(value, lines, F)
    return value


@settings(max_examples=1500, deadline=None)
@given(st.text(alphabet=YAML_CHARS, max_size=120))
def test_yaml_ish_text(text: str) -> None:
    load_safely(text)


@settings(max_examples=400, deadline=None)
@given(st.text(max_size=200))
def test_any_text(text: str) -> None:
    load_safely(text)


@pytest.fixture(scope="module")
def fuzz_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("fuzz")


@settings(
    max_examples=300, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(data=st.binary(max_size=200) | st.text(alphabet=YAML_CHARS, max_size=80).map(str.encode))
def test_any_bytes_from_a_file(fuzz_dir: Path, data: bytes) -> None:
    path = fuzz_dir / "input.yaml"
    path.write_bytes(data)
    try:
        with time_limit(SECONDS_PER_EXAMPLE):
            value, text = load_file(path)
    except TaskFileError as error:
        assert all(d.mark.file == str(path) for d in error.diagnostics)
        return
    check_value(value, text.splitlines() or [""], str(path))


@st.composite
def mutated_task(draw: st.DrawFn) -> str:
    """The task above after a few character edits and indentation changes."""
    text = TASK
    for _ in range(draw(st.integers(1, 6))):
        kind = draw(st.sampled_from(["insert", "delete", "swap", "indent", "duplicate"]))
        at = draw(st.integers(0, max(len(text) - 1, 0)))
        if kind == "insert":
            text = text[:at] + draw(st.sampled_from(YAML_CHARS)) + text[at:]
        elif kind == "delete":
            text = text[:at] + text[at + 1 :]
        elif kind == "swap" and at + 1 < len(text):
            text = text[:at] + text[at + 1] + text[at] + text[at + 2 :]
        else:
            lines = text.split("\n")
            index = draw(st.integers(0, len(lines) - 1))
            if kind == "duplicate":
                lines.insert(index, lines[index])
            else:
                delta = draw(st.integers(-4, 4))
                stripped = lines[index].lstrip(" ")
                indent = max(0, len(lines[index]) - len(stripped) + delta)
                lines[index] = " " * indent + stripped
            text = "\n".join(lines)
    return text


def test_the_unmutated_task_loads() -> None:
    value = load_safely(TASK)
    assert value is not None and value["alias"] == [1, 2]


@settings(max_examples=1000, deadline=None)
@given(mutated_task())
def test_mutated_task(text: str) -> None:
    load_safely(text)


NUMERIC_IN_YAML_1_2_ONLY = re.compile(
    r"[-+]?[0-9.]*[0-9][0-9.]*[eE][-+]?[0-9]+|0o[0-7]+|[-+]?[0-9]+\."
)

# PyYAML's emitter writes NEL/LS/PS raw inside quotes, and its YAML 1.1 scanner then folds them.
plain_text = st.text(st.characters(exclude_characters="\x85\u2028\u2029"), max_size=30)
texts = plain_text.filter(lambda s: not NUMERIC_IN_YAML_1_2_ONLY.fullmatch(s))
keys = texts.filter(lambda s: len(s) <= 12)
scalars = st.none() | st.booleans() | st.integers() | st.floats(allow_nan=False) | texts
documents = st.recursive(
    scalars,
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(keys, inner, max_size=4),
    max_leaves=20,
)


@settings(max_examples=300, deadline=None)
@given(documents, st.sampled_from([None, False, True]))
def test_round_trip_of_dumped_values(value: Any, flow: bool | None) -> None:
    """PyYAML's safe_dump of plain data loads back to the same data (and marks lie in the text)."""
    text = yaml.safe_dump({"doc": value}, default_flow_style=flow, allow_unicode=True)
    loaded = load_safely(text)
    assert loaded == {"doc": value}
