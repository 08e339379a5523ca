"""Every class of task-file mistake gets a diagnostic at the exact file:line:col."""

from __future__ import annotations

from pathlib import Path

import pytest

from paperhand.tasks.diagnostics import TaskFileError


def errors_of(load, path: Path) -> list[str]:
    with pytest.raises(TaskFileError) as caught:
        load(path)
    return [str(d) for d in caught.value.diagnostics]


def only(load, path: Path) -> str:
    found = errors_of(load, path)
    assert len(found) == 1, found
    return found[0]


def test_unknown_primitive_suggests_the_closest_name(write, load):
    path = write("""\
        macros:
          valley_fold:
            steps: [{do: t_work}]
        steps:
          - do: valey_fold
        """)
    message = only(load, path)
    assert message.startswith(f"{path}:13:9: error: unknown primitive or macro 'valey_fold'")
    assert "did you mean 'valley_fold'?" in message


def test_unknown_parameter_key_suggests_the_key_with_its_unit(write, load):
    path = write("""\
        steps:
          - do: t_work
            with: {duration: 2}
        """)
    message = only(load, path)
    assert message.startswith(f"{path}:11:12: error: unknown key 'duration'")
    assert "did you mean 'duration_s'?" in message


def test_wrong_type_names_expected_and_found(write, load):
    path = write("""\
        steps:
          - do: t_work
            with:
              duration_s: "2 s"
        """)
    message = only(load, path)
    assert message.startswith(f"{path}:12:19: error: parameters of 't_work': duration_s:")
    assert "expected a number, found the text '2 s'" in message


def test_missing_required_parameter(write, load):
    path = write("""\
        steps:
          - check: {t_near: {within_mm: 3}}
        """)
    message = only(load, path)
    assert message.startswith(f"{path}:10:21: error: missing required key 'points'")


def test_reference_to_undefined_point(write, load):
    path = write("""\
        steps:
          - do: t_touch
            with: {points: [C, E]}
        """)
    message = only(load, path)
    assert message.startswith(f"{path}:11:24: error: parameters of 't_touch': points.1: "
                              "unknown point 'E'")


def test_unknown_marker_colour(write, load):
    text = """\
        schema: paperhand/task@1
        name: demo
        robot: test-double
        world: {name: test-table}
        sheet:
          size_mm: [150, 150]
          corners: {A: [0, 0], B: [150, 0]}
          markers: {A: orange, B: magenta}
        steps: [{do: t_work}]
        """
    path = write(text, header=False)
    message = only(load, path)
    assert message.startswith(f"{path}:8:27: error: unknown marker colour 'magenta'")


def test_non_positive_timeout(write, load):
    path = write("""\
        steps:
          - do: t_work
            timeout_s: 0
        """)
    message = only(load, path)
    assert message.startswith(f"{path}:11:16: error: 'do' node: timeout_s:")
    assert "greater than 0" in message


def test_include_cycle_shows_the_cycle(write, load):
    write("schema: paperhand/library@1\ninclude: [b.yaml]\n", "a.yaml", header=False)
    b = write("schema: paperhand/library@1\ninclude: [a.yaml]\n", "b.yaml", header=False)
    path = write("include: [a.yaml]\nsteps: [{do: t_work}]\n")
    message = only(load, path)
    assert message.startswith(f"{b}:2:11: error: include cycle: a.yaml → b.yaml → a.yaml")


def test_macro_recursion_shows_the_cycle(write, load):
    path = write("""\
        macros:
          outer:
            steps: [{do: inner}]
          inner:
            steps: [{do: outer}]
        steps: [{do: outer}]
        """)
    message = only(load, path)
    assert message.startswith(f"{path}:13:18: error: macro recursion: outer → inner → outer")


def test_duplicate_keys_are_refused(write, load):
    path = write("""\
        steps:
          - do: t_work
            retry: 1
            retry: 2
        """)
    message = only(load, path)
    assert message.startswith(f"{path}:12:5: error: duplicate key 'retry'")


def test_python_tags_never_construct_objects(write, load):
    path = write("""\
        steps:
          - do: !!python/object/apply:os.system ["echo hacked"]
        """)
    message = only(load, path)
    assert message.startswith(f"{path}:10:9: error:")
    assert "tag" in message


def test_empty_and_non_utf8_files(tmp_path, load):
    empty = tmp_path / "empty.yaml"
    empty.write_text("# nothing here\n")
    assert "empty" in only(load, empty)
    latin = tmp_path / "latin.yaml"
    latin.write_bytes(b"name: caf\xe9\n")
    assert only(load, latin).startswith(f"{latin}:1:10: error:")


def test_billion_laughs_is_refused(write, load):
    lines = ['a0: &a0 ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]']
    for i in range(1, 10):
        lines.append(f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 9) + "]")
    path = write("\n".join(lines) + "\n", header=False)
    message = only(load, path)
    assert "alias" in message


def test_unknown_world_robot_mismatch_and_bad_world_parameter(write, load):
    text = """\
        schema: paperhand/task@1
        name: demo
        robot: test-double
        world: {name: test-table, with: {friction: -1}}
        stack: {size_mm: [91, 55], count: 0}
        steps: [{do: t_work}]
        """
    found = errors_of(load, write(text, header=False))
    assert any(":4:44: error: parameters of world 'test-table': friction:" in e for e in found)
    assert any(":5:35: error: stack: count:" in e for e in found)


def test_primitive_of_another_robot_is_refused(write, load):
    path = write("steps: [{do: feed}]\n")
    message = only(load, path)
    assert "runs on senoo-hand, not on this task's robot 'test-double'" in message


def test_all_problems_of_a_file_are_reported_at_once(write, load):
    path = write("""\
        steps:
          - do: t_wrok
          - do: t_work
            with: {duration_s: -1}
          - check: {t_near: [A, Z]}
          - sequence: []
        success:
          - {t_flog: ok}
        """)
    found = errors_of(load, path)
    assert len(found) == 5, found
    lines = [int(e.split(":")[1]) for e in found]
    assert lines == sorted(lines)


def test_condition_used_as_a_primitive_and_vice_versa(write, load):
    path = write("""\
        steps:
          - do: t_flag
          - check: t_work
        """)
    found = errors_of(load, path)
    assert "is a condition, not a primitive" in found[0]
    assert "is a primitive, not a condition" in found[1]


def test_repeat_needs_until_or_count(write, load):
    path = write("""\
        steps:
          - repeat: [{do: t_work}]
        """)
    assert "exactly one of `until: CONDITION` or `count: N`" in only(load, path)


def test_macro_argument_errors_point_at_the_call(write, load):
    path = write("""\
        macros:
          fold:
            params:
              bring: {type: point}
              onto: {type: point}
            steps: [{do: t_touch, with: {points: ["${bring}", "${onto}"]}}]
        steps:
          - do: fold
            with: {bring: C, onto: Q, depth: 2}
        """)
    found = errors_of(load, path)
    assert any(f"{path}:17:31: error: macro 'fold' has no parameter 'depth'" in e for e in found)
    assert any(f"{path}:17:28: error: argument 'onto' of macro 'fold': unknown point 'Q'" in e
               for e in found)


def test_point_definitions_cycles_and_off_sheet(write, load):
    text = """\
        schema: paperhand/task@1
        name: demo
        robot: test-double
        world: {name: test-table}
        sheet:
          size_mm: [100, 100]
          points:
            A: [0, 0]
            F: [120, 0]
            P: {midpoint: [A, Q]}
            Q: {midpoint: [P, A]}
        steps: [{do: t_work}]
        """
    found = errors_of(load, write(text, header=False))
    assert any("points defined in a cycle: P → Q → P" in e for e in found)
    assert any(":9:5: error: point 'F' at (120, 0) mm is off the sheet" in e for e in found)


def test_macro_may_not_shadow_a_primitive(write, load):
    path = write("""\
        macros:
          t_work:
            steps: [{do: t_flag}]
        steps: [{do: t_work}]
        """)
    found = errors_of(load, path)
    assert any(f"{path}:10:3: error: macro 't_work' has the name of a registered primitive" in e
               for e in found)


def test_a_value_with_its_unit_gets_a_fix(write, load):
    path = write("""\
        steps:
          - do: t_work
            with: {duration_s: 2 s}
        """)
    assert "write the number alone, e.g. duration_s: 2" in only(load, path)


def test_a_bad_decoration_does_not_hide_errors_in_the_step(write, load):
    path = write("""\
        steps:
          - do: t_touch
            with: {points: [C, E]}
            retry: -1
        """)
    found = errors_of(load, path)
    assert any(":12:12: error: 'do' node: retry:" in e for e in found)
    assert any("unknown point 'E'" in e for e in found)


def test_folding_a_point_onto_itself_is_refused_with_the_call_site(write, load):
    text = """\
        schema: paperhand/task@1
        name: same
        robot: dual-arm
        world: {name: origami-table, with: {fold: [C, A]}}
        sheet:
          size_mm: [150, 150]
          points: {A: [0, 0], B: [150, 0], C: [150, 150], D: [0, 150], Z: [150, 150]}
        include: ["paperhand:folds.yaml"]
        steps:
          - do: valley_fold
            with: {bring: C, onto: Z}
        """
    path = write(text, header=False)
    found = errors_of(load, path)
    assert len(found) == 1, found
    assert found[0].startswith(f"{path}:10:9: error: ")
    assert "C and Z are the same point of the sheet" in found[0]
    assert "raised in macro 'valley_fold' at " in found[0] and "folds.yaml:" in found[0]
