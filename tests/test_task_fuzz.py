"""Fuzzing the whole task pipeline: mutated task files only ever raise TaskFileError."""

from __future__ import annotations

from pathlib import Path

from doubles import double_catalog
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from paperhand.tasks.compiler import compile_task
from paperhand.tasks.diagnostics import TaskFileError
from paperhand.tasks.load import load_task

TASK = """\
schema: paperhand/task@1
name: demo
robot: test-double
world: {name: test-table, with: {friction: 0.5}}
sheet:
  size_mm: [150, 150]
  corners: {A: [0, 0], B: [150, 0], C: [150, 150], D: [0, 150]}
  points: {M: {midpoint: [A, C]}}
  markers: {A: orange, C: yellow}
params:
  n: {type: integer, default: 2}
macros:
  touch:
    params: {p: {type: point}, q: {type: point, default: A}}
    steps:
      - do: t_touch
        with: {points: ["${p}", "${q}"]}
        expect: {t_near: ["${p}", "${q}"], within_mm: 2}
steps:
  - do: t_work
    with: {tag: first, duration_s: 0.1}
    timeout_s: 1
    retry: 1
    fallback: {do: t_work}
  - {do: touch, with: {p: C}}
  - repeat: [{do: t_work}]
    count: ${n}
  - guard: {not: {t_flag: stop}}
    steps: [{do: t_work}]
  - parallel: [{do: t_work}, {check: {any: [{t_flag: a}, {t_flag: b}]}}]
    policy: one
success:
  - {t_near: [C, M]}
"""

TOKENS = ["do", "with", "steps", "repeat", "until", "count", "guard", "check", "not", "all",
          "any", "fallback", "sequence", "parallel", "${n}", "${p}", "t_work", "t_flag",
          "retry", "timeout_s", "-1", "0", "1e9", "[]", "{}", "null", "true", "A", "Z", "&x",
          "*x", "!!str", ":", "- ", "  ", "\n", '"', "'"]


@st.composite
def mutated(draw: st.DrawFn) -> str:
    text = TASK
    for _ in range(draw(st.integers(1, 4))):
        kind = draw(st.sampled_from(["insert", "delete", "replace", "swap-lines"]))
        at = draw(st.integers(0, len(text)))
        if kind == "insert":
            text = text[:at] + draw(st.sampled_from(TOKENS)) + text[at:]
        elif kind == "delete":
            text = text[:at] + text[at + draw(st.integers(1, 12)):]
        elif kind == "replace":
            text = text[:at] + draw(st.sampled_from(TOKENS)) + text[at + 3:]
        else:
            lines = text.splitlines(keepends=True)
            i = draw(st.integers(0, len(lines) - 1))
            j = draw(st.integers(0, len(lines) - 1))
            lines[i], lines[j] = lines[j], lines[i]
            text = "".join(lines)
    return text


def test_the_unmutated_task_is_valid(tmp_path: Path):
    path = tmp_path / "task.yaml"
    path.write_text(TASK)
    compile_task(load_task(path, double_catalog()))


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                  HealthCheck.function_scoped_fixture])
@given(text=mutated())
def test_mutated_tasks_load_compile_or_raise_task_file_error(tmp_path: Path, text: str):
    path = tmp_path / "task.yaml"
    path.write_text(text)
    try:
        graph = load_task(path, double_catalog())
    except TaskFileError as error:
        assert error.diagnostics, "a TaskFileError always carries diagnostics"
        for diagnostic in error.diagnostics:
            assert diagnostic.mark.line >= 1 and diagnostic.mark.col >= 1
            assert diagnostic.mark.file != "<unknown>", str(diagnostic)
            assert str(diagnostic).startswith(str(diagnostic.mark.file))
        return
    compile_task(graph)
