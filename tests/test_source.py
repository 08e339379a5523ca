"""The safe, source-mapped YAML loader: values, marks and every refusal, with exact positions."""

from __future__ import annotations

import copy
import math
import pickle
from pathlib import Path

import pytest

from paperhand.tasks import source
from paperhand.tasks.diagnostics import Diagnostic, Mark, TaskFileError
from paperhand.tasks.source import UNKNOWN_MARK, YMap, YSeq, load_file, load_text, mark_of

F = "task.yaml"


def errors(text: str) -> list[Diagnostic]:
    with pytest.raises(TaskFileError) as caught:
        load_text(text, F)
    raised = caught.value
    assert raised.__cause__ is None
    assert raised.__context__ is None or raised.__suppress_context__
    return caught.value.diagnostics


def error(text: str) -> Diagnostic:
    found = errors(text)
    assert len(found) == 1, found
    return found[0]


def at(line: int, col: int) -> Mark:
    return Mark(F, line, col)


class TestScalars:
    def test_core_schema(self) -> None:
        doc = load_text(
            "a: [1, -2, +3, 007, 0x1f, 0o17, 2.5, 1e3, -.5e-2, .inf, -.Inf, 1_000]\n"
            "b: [true, False, TRUE, yes, no, on, off, y, n]\n"
            "c: [~, null, Null, '', '1', \"true\", 2024-01-01, 12:30]\n"
            "d: |\n  two\n  lines\n"
            "e:\n",
            F,
        )
        assert doc["a"] == [1, -2, 3, 7, 31, 15, 2.5, 1000.0, -0.005, math.inf, -math.inf, "1_000"]
        assert [type(v) for v in doc["a"][:6]] == [int] * 6
        assert isinstance(doc["a"][7], float)
        assert doc["b"] == [True, False, True, "yes", "no", "on", "off", "y", "n"]
        assert doc["c"] == [None, None, None, "", "1", "true", "2024-01-01", "12:30"]
        assert doc["d"] == "two\nlines\n"
        assert doc["e"] is None

    def test_nan(self) -> None:
        assert math.isnan(load_text("x: .nan", F)["x"])

    def test_scalar_document(self) -> None:
        assert load_text("just text\n", F) == "just text"
        assert load_text("~", F) is None

    def test_number_with_too_many_digits(self) -> None:
        problem = error("x: " + "9" * 5000 + "\n")
        assert problem.mark == at(1, 4)
        assert "more than 1000 digits" in problem.message


class TestMarks:
    TEXT = (
        "schema: paperhand/task@1\n"  # 1
        "steps:\n"  # 2
        "  - do: valley_fold\n"  # 3
        "    with:\n"  # 4
        "      bring: C\n"  # 5
        "      onto: [A, {x: 1}]\n"  # 6
        "  - check: {coincide: [C, A], within_mm: 5}\n"  # 7
    )

    def test_nested_keys_values_items(self) -> None:
        doc = load_text(self.TEXT, F)
        assert isinstance(doc, YMap) and doc.mark == at(1, 1)
        assert doc.key_marks == {"schema": at(1, 1), "steps": at(2, 1)}
        assert doc.value_marks == {"schema": at(1, 9), "steps": at(3, 3)}
        steps = doc["steps"]
        assert isinstance(steps, YSeq) and steps.mark == at(3, 3)
        assert steps.item_marks == [at(3, 5), at(7, 5)]
        first = steps[0]
        assert first.key_marks["with"] == at(4, 5) and first.value_marks["with"] == at(5, 7)
        onto = first["with"]["onto"]
        assert onto.mark == at(6, 13) and onto.item_marks == [at(6, 14), at(6, 17)]
        assert onto[1].key_marks["x"] == at(6, 18) and onto[1].value_marks["x"] == at(6, 21)
        check = steps[1]["check"]
        assert check.mark == at(7, 12)
        assert check.key_marks == {"coincide": at(7, 13), "within_mm": at(7, 31)}
        assert check["coincide"].item_marks == [at(7, 24), at(7, 27)]

    def test_mark_of(self) -> None:
        doc = load_text(self.TEXT, F)
        assert mark_of(doc, ()) == at(1, 1)
        assert mark_of(doc, ("steps", 0, "with", "bring")) == at(5, 14)
        assert mark_of(doc, ("steps", 0, "with", "bring"), key=True) == at(5, 7)
        assert mark_of(doc, ("steps", 0, "with", "onto", 1, "x")) == at(6, 21)
        assert mark_of(doc, ("steps", -1)) == at(7, 5)

    def test_mark_of_falls_back_to_the_nearest_node(self) -> None:
        doc = load_text(self.TEXT, F)
        assert mark_of(doc, ("steps", 0, "with", "missing")) == at(5, 7)
        assert mark_of(doc, ("steps", 9, "do")) == at(3, 3)
        assert mark_of(doc, ("steps", "zero")) == at(3, 3)
        assert mark_of(doc, ("steps", True)) == at(3, 3)
        assert mark_of(doc, ("schema", "deeper", 3)) == at(1, 9)
        assert mark_of(doc, ("nope",), key=True) == at(1, 1)
        assert mark_of("scalar document", ("x",)) == UNKNOWN_MARK
        assert mark_of(None, ()) == UNKNOWN_MARK

    def test_values_are_plain_containers(self) -> None:
        doc = load_text(self.TEXT, F)
        assert doc == {
            "schema": "paperhand/task@1",
            "steps": [
                {"do": "valley_fold", "with": {"bring": "C", "onto": ["A", {"x": 1}]}},
                {"check": {"coincide": ["C", "A"], "within_mm": 5}},
            ],
        }

    def test_built_like_dict_and_list(self) -> None:
        built = YMap({"a": 1})
        assert built == {"a": 1} and built.mark == UNKNOWN_MARK and built.key_marks == {}
        assert YSeq([1, 2]) == [1, 2] and YSeq().item_marks == []

    def test_copy_and_pickle_keep_marks(self) -> None:
        doc = load_text(self.TEXT, F)
        for clone in (copy.deepcopy(doc), pickle.loads(pickle.dumps(doc))):
            assert clone == doc and clone.value_marks == doc.value_marks
            assert clone["steps"].item_marks == doc["steps"].item_marks

    def test_columns_count_characters_not_bytes(self) -> None:
        doc = load_text("näme: 'ü'\nx: [é, ü]\n", F)
        assert doc.value_marks["näme"] == at(1, 7)
        assert doc["x"].item_marks == [at(2, 5), at(2, 8)]


class TestFiles:
    def test_load_file_returns_document_and_text(self, tmp_path: Path) -> None:
        path = tmp_path / "t.yaml"
        path.write_text("a: 1\n", encoding="utf-8")
        doc, text = load_file(path)
        assert doc == {"a": 1} and text == "a: 1\n"
        assert doc.mark == Mark(str(path), 1, 1)

    def test_marks_name_the_path_as_given(self, tmp_path: Path, monkeypatch) -> None:
        monkeypatch.chdir(tmp_path)
        Path("t.yaml").write_text("a: [1]\n", encoding="utf-8")
        doc, _ = load_file("t.yaml")
        assert doc["a"].item_marks == [Mark("t.yaml", 1, 5)]

    def test_byte_order_mark_is_skipped(self, tmp_path: Path) -> None:
        path = tmp_path / "t.yaml"
        path.write_bytes(b"\xef\xbb\xbfa: 1\n")
        doc, text = load_file(path)
        assert doc == {"a": 1} and doc.value_marks["a"] == Mark(str(path), 1, 4)
        assert text == "a: 1\n"

    def test_not_utf8(self, tmp_path: Path) -> None:
        path = tmp_path / "latin1.yaml"
        path.write_bytes("a: 1\nnäme: caf".encode() + b"\xe9\n")
        with pytest.raises(TaskFileError) as caught:
            load_file(path)
        (problem,) = caught.value.diagnostics
        assert problem.mark == Mark(str(path), 2, 10)
        assert "not UTF-8" in problem.message and "0xe9" in problem.found
        assert "UTF-8" in problem.hint

    def test_not_utf8_on_the_first_line_after_a_bom(self, tmp_path: Path) -> None:
        path = tmp_path / "t.yaml"
        path.write_bytes(b"\xef\xbb\xbfab\xff\n")
        with pytest.raises(TaskFileError) as caught:
            load_file(path)
        assert caught.value.diagnostics[0].mark == Mark(str(path), 1, 3)

    def test_not_utf8_after_crlf_lines(self, tmp_path: Path) -> None:
        path = tmp_path / "t.yaml"
        path.write_bytes(b"a: 1\r\nb: 2\r\nc: \xc3\x28\r\n")
        with pytest.raises(TaskFileError) as caught:
            load_file(path)
        assert caught.value.diagnostics[0].mark == Mark(str(path), 3, 4)

    def test_missing_file(self, tmp_path: Path) -> None:
        path = tmp_path / "absent.yaml"
        with pytest.raises(TaskFileError) as caught:
            load_file(path)
        (problem,) = caught.value.diagnostics
        assert problem.mark == Mark(str(path), 1, 1) and "cannot read" in problem.message

    def test_too_large(self, tmp_path: Path, monkeypatch) -> None:
        monkeypatch.setattr(source, "MAX_BYTES", 10)
        path = tmp_path / "big.yaml"
        path.write_text("a: 12345678901\n", encoding="utf-8")
        with pytest.raises(TaskFileError, match="too large"):
            load_file(path)
        with pytest.raises(TaskFileError, match="too large"):
            load_text("a: 12345678901\n", F)


class TestEmpty:
    @pytest.mark.parametrize("text", ["", "   \n\n\t\n", "\r\n", "---\n", "---\n...\n"])
    def test_empty(self, text: str) -> None:
        problem = error(text)
        assert problem.mark == at(1, 1) and problem.message.startswith("the file is empty")
        assert "schema: paperhand/task@1" in problem.hint

    @pytest.mark.parametrize(
        "text", ["# only a comment\n", "\n  # one\n\t# two\n", "--- # c\n", "# c\n---\n# d\n"]
    )
    def test_comments_only(self, text: str) -> None:
        problem = error(text)
        assert problem.mark == at(1, 1) and "only comments" in problem.message


class TestSyntax:
    @pytest.mark.parametrize(
        ("text", "mark", "words"),
        [
            ("a: b: c\n", (1, 5), "mapping values are not allowed"),
            ("a:\n\tb: 1\n", (2, 1), "a tab where YAML expects indentation"),
            ("a: [1, 2\nb: 3\n", (2, 2), "expected ',' or ']'"),
            ("a: 'open\n", (2, 1), "unexpected end of stream"),
            ("a:\n  - 1\n  b: 2\n", (3, 3), "end of the indented block"),
            ("key: @at\n", (1, 6), "cannot start any token"),
            ("x: 1\n y: 2\n", (2, 3), "mapping values are not allowed"),
        ],
    )
    def test_syntax_error_position(self, text: str, mark: tuple[int, int], words: str) -> None:
        problem = error(text)
        assert problem.mark == at(*mark)
        assert problem.message.startswith("YAML syntax error: ") and words in problem.message
        assert problem.hint
        assert "Traceback" not in str(problem) and "yaml." not in str(problem)

    def test_context_is_named(self) -> None:
        problem = error("a: [1, 2\n")
        assert problem.found == "while parsing a flow sequence that starts at line 1, col 4"

    def test_context_without_a_position_is_left_out(self) -> None:
        assert error("key: @at\n").found == ""

    def test_control_character(self) -> None:
        problem = error("a: 1\nb: x\x07y\n")
        assert problem.mark == at(2, 5) and "U+0007" in problem.message

    @pytest.mark.parametrize("newline", ["\n", "\r\n", "\r"])
    def test_control_character_line_counts_like_the_parser(self, newline: str) -> None:
        text = newline.join(["a: 1", "b: 2", "c: \x00"])
        assert error(text).mark == at(3, 4)
        assert load_text(text.replace("\x00", "[x]"), F)["c"].mark == at(3, 4)

    def test_syntax_error_keeps_earlier_problems(self) -> None:
        found = errors("a: !!str x\nb: [1\n")
        assert [d.mark for d in found] == [at(1, 4), at(3, 1)]


class TestDuplicateKeys:
    def test_every_duplicate_at_every_depth(self) -> None:
        text = (
            "name: one\n"  # 1
            "steps:\n"  # 2
            "  - do: a\n"  # 3
            "    with: {x: 1, y: 2, x: 3}\n"  # 4
            "    do: b\n"  # 5
            "name: two\n"  # 6
            "name: three\n"  # 7
        )
        found = errors(text)
        assert [(d.mark, d.message) for d in found] == [
            (at(4, 24), "duplicate key 'x' (first at line 4, col 12)"),
            (at(5, 5), "duplicate key 'do' (first at line 3, col 5)"),
            (at(6, 1), "duplicate key 'name' (first at line 1, col 1)"),
            (at(7, 1), "duplicate key 'name' (first at line 1, col 1)"),
        ]
        assert found[0].found == "'x' again; it was first set at line 4"
        assert all(d.hint for d in found)

    def test_quoted_and_plain_spellings_are_the_same_key(self) -> None:
        assert error("a: 1\n'a': 2\n").mark == at(2, 1)


class TestTags:
    @pytest.mark.parametrize(
        ("text", "mark", "tag"),
        [
            ("a: !!python/object:os.system x\n", (1, 4), "!!python/object:os.system"),
            ("a: !!python/name:os.system\n", (1, 4), "!!python/name:os.system"),
            ("x:\n  - !custom 1\n", (2, 5), "!custom"),
            ("a: !!str 3\n", (1, 4), "!!str"),
            ("a: ! 3\n", (1, 4), "!"),
            ("a: !!map {b: 1}\n", (1, 4), "!!map"),
            ("!!seq [1]\n", (1, 1), "!!seq"),
            ("a: !<tag:example.com:x> 1\n", (1, 4), "tag:example.com:x"),
        ],
    )
    def test_tags_are_refused(self, text: str, mark: tuple[int, int], tag: str) -> None:
        problem = error(text)
        assert problem.mark == at(*mark)
        assert problem.message == f"tags are not allowed in task files: found '{tag}'"
        assert "remove the tag" in problem.hint

    def test_every_tag_is_reported(self) -> None:
        found = errors("a: !x 1\nb: [!y 2, !!int 3]\n")
        assert [d.mark for d in found] == [at(1, 4), at(2, 5), at(2, 11)]

    def test_tag_directive(self) -> None:
        problem = error("%TAG !e! tag:example.com,2000:\n---\na: 1\n")
        assert problem.mark == at(1, 1) and "tags are not allowed" in problem.message

    def test_no_code_runs(self, tmp_path: Path) -> None:
        flag = tmp_path / "ran"
        text = f'a: !!python/object/apply:os.system ["touch {flag}"]\n'
        assert error(text).mark == at(1, 4)
        assert not flag.exists()


class TestDocuments:
    def test_second_document(self) -> None:
        problem = error("a: 1\n---\nb: 2\n")
        assert problem.mark == at(2, 1) and "second" in problem.message

    def test_second_empty_document(self) -> None:
        assert error("---\na: 1\n...\n---\n").mark == at(4, 1)

    def test_explicit_start_and_end_are_fine(self) -> None:
        assert load_text("%YAML 1.2\n---\na: 1\n...\n", F) == {"a": 1}


class TestKeys:
    @pytest.mark.parametrize(
        ("text", "col", "found", "hint"),
        [
            ("1: a\n", 1, "the number 1", "'1':"),
            ("2.5: a\n", 1, "the number 2.5", "'2.5':"),
            ("true: a\n", 1, "the boolean true", "'true':"),
            ("~: a\n", 1, "the null value ~", "'~':"),
            ("? [a]\n: b\n", 3, "a list", "never a list or mapping"),
            ("{? {a: 1} : b}\n", 4, "a mapping", "never a list or mapping"),
            ("? \n: b\n", 2, "nothing before ':'", "write the key before the ':'"),
        ],
    )
    def test_non_text_keys(self, text: str, col: int, found: str, hint: str) -> None:
        problem = error(text)
        assert problem.mark == at(1, col)
        assert problem.message == "a mapping key must be text"
        assert problem.found == found and hint in problem.hint

    def test_number_key_position_and_hint(self) -> None:
        problem = error("steps:\n  - with:\n      1: x\n")
        assert problem.mark == at(3, 7)
        assert problem.hint == "quote it to make it text: '1':"

    def test_quoted_keys_are_text(self) -> None:
        assert load_text("'1': a\n\"true\": b\nyes: c\non: d\n", F) == {
            "1": "a",
            "true": "b",
            "yes": "c",
            "on": "d",
        }

    def test_merge_key(self) -> None:
        problem = error("base: &b {x: 1}\nuse:\n  <<: *b\n")
        assert problem.mark == at(3, 3) and "merge keys" in problem.message
        assert load_text("'<<': 1\n", F) == {"<<": 1}


class TestAliases:
    def test_alias_is_an_independent_copy(self) -> None:
        doc = load_text("a: &p {x: [1, 2]}\nb: *p\nc: *p\n", F)
        assert doc["b"] == doc["c"] == {"x": [1, 2]}
        doc["b"]["x"].append(3)
        assert doc["a"]["x"] == [1, 2] and doc["c"]["x"] == [1, 2]
        assert doc.value_marks["b"] == at(2, 4)
        assert doc["b"].key_marks["x"] == at(1, 8)

    def test_scalar_alias(self) -> None:
        assert load_text("a: &n 3\nb: *n\n", F) == {"a": 3, "b": 3}

    def test_billion_laughs(self) -> None:
        lines = ['a: &a ["lol","lol","lol","lol","lol","lol","lol","lol","lol"]']
        for level in "bcdefghi":
            previous = chr(ord(level) - 1)
            lines.append(f"{level}: &{level} [" + ",".join([f"*{previous}"] * 9) + "]")
        problem = error("\n".join(lines) + "\n")
        assert problem.message == "the aliases expand to more than 100000 values (at '*e')"
        assert problem.mark.line == 6

    def test_wide_alias_fan_out(self) -> None:
        text = "a: &a [" + ",".join(["x"] * 1000) + "]\nb: [" + ",".join(["*a"] * 200) + "]\n"
        assert "aliases expand" in error(text).message

    def test_recursive_alias(self) -> None:
        problem = error("a: &x\n  - 1\n  - *x\n")
        assert problem.mark == at(3, 5) and "recursive" in problem.message

    def test_undefined_alias(self) -> None:
        problem = error("a: 1\nb: *nope\n")
        assert problem.mark == at(2, 4) and problem.message == "alias '*nope' refers to no anchor"

    def test_anchor_defined_twice(self) -> None:
        problem = error("a: &x 1\nb: &x 2\n")
        assert problem.mark == at(2, 4) and "defined twice" in problem.message


class TestLimits:
    def test_depth_limit(self) -> None:
        load_text("[" * 200 + "]" * 200, F)
        problem = error("[" * 201 + "]" * 201)
        assert problem.mark == at(1, 201) and "more than 200 levels" in problem.message

    def test_very_deep_input_is_refused_not_recursed(self) -> None:
        problem = error("a:\n" + "".join(" " * i + "- \n" for i in range(1, 300)))
        assert "levels deep" in problem.message

    def test_depth_through_aliases(self) -> None:
        inner = "[" * 150 + "]" * 150
        problem = error(f"a: &deep {inner}\nb: {'[' * 60}*deep{']' * 60}\n")
        assert problem.mark == at(2, 64) and "levels deep" in problem.message

    def test_node_limit_without_aliases(self, monkeypatch) -> None:
        monkeypatch.setattr(source, "MAX_NODES", 10)
        problem = error("[" + ",".join(["1"] * 20) + "]")
        assert problem.message == "the document holds more than 10 values"
        assert problem.mark == at(1, 20)
