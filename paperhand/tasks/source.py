"""Safe, source-mapped YAML loading for task files.

The document is built from PyYAML's event stream (``yaml.SafeLoader`` as parser only): nothing
is ever constructed from a tag, so loading cannot execute code. Mappings and sequences come back
as :class:`YMap` / :class:`YSeq`, which remember where they and their parts are in the text.
Scalars follow YAML 1.2's core schema: only ``true``/``false`` are booleans, so ``yes``/``no``/
``on``/``off`` stay text. Every problem becomes a :class:`Diagnostic` in a :class:`TaskFileError`.

Refused: text that is not UTF-8 or holds control characters, files with no content, syntax
errors, a second document, any tag, non-text keys, merge keys (``<<``), duplicate keys (all of
them are reported), undefined, redefined or recursive anchors, and documents past the limits
below (counted after alias expansion, so an alias bomb stops after at most MAX_NODES copies).
"""

from __future__ import annotations

import codecs
import math
import os
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import yaml
from yaml import events

from paperhand.tasks.diagnostics import Diagnostic, Mark, TaskFileError

MAX_DEPTH = 200
MAX_NODES = 100_000
MAX_BYTES = 1024 * 1024
MAX_NUMBER_DIGITS = 1000
UNKNOWN_MARK = Mark("<unknown>", 1, 1)

_NULL = re.compile(r"~|null|Null|NULL")
_BOOL = {"true": True, "True": True, "TRUE": True, "false": False, "False": False, "FALSE": False}
_INT = re.compile(r"[-+]?[0-9]+")
_OCT = re.compile(r"0o[0-7]+")
_HEX = re.compile(r"0x[0-9a-fA-F]+")
_FLOAT = re.compile(r"[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?")
_INF = re.compile(r"[-+]?\.(inf|Inf|INF)")
_NAN = re.compile(r"\.(nan|NaN|NAN)")
_YAML_TAG_PREFIX = "tag:yaml.org,2002:"

_SCALAR_HINT = "quote it to make it text"
_TAG_HINT = (
    "remove the tag: values are plain text, numbers, true/false, lists and mappings; "
    "quote a value to make it text"
)


class YMap(dict):
    """A YAML mapping: a plain ``dict`` of the values, plus where each part is in the text.

    Built like a ``dict``; the marks default to "unknown" until the loader (or a caller) sets them.
    """

    mark: Mark
    key_marks: dict[str, Mark]
    value_marks: dict[str, Mark]

    def __init__(self, items: Any = (), /) -> None:
        super().__init__(items)
        self.mark = UNKNOWN_MARK
        self.key_marks = {}
        self.value_marks = {}


class YSeq(list):
    """A YAML sequence: a plain ``list`` of the values, plus where each item is in the text.

    Built like a ``list``; the marks default to "unknown" until the loader (or a caller) sets them.
    """

    mark: Mark
    item_marks: list[Mark]

    def __init__(self, items: Any = (), /) -> None:
        super().__init__(items)
        self.mark = UNKNOWN_MARK
        self.item_marks = []


def load_file(path: str | os.PathLike[str]) -> tuple[Any, str]:
    """Load one task file; returns ``(document, text)``. Marks name the path as given."""
    filename = os.fspath(path)
    try:
        with open(path, "rb") as stream:
            data = stream.read(MAX_BYTES + 1)
    except OSError as error:
        reason = error.strerror or str(error)
        diagnostic = Diagnostic(Mark(filename, 1, 1), f"cannot read the file: {reason}")
        raise TaskFileError([diagnostic]) from None
    if len(data) > MAX_BYTES:
        raise TaskFileError([_too_big(filename)])
    text = _decode(data, filename)
    return load_text(text, filename), text


def load_text(text: str, filename: str) -> Any:
    """Load one YAML document from ``text``; ``filename`` is used in the marks."""
    if len(text) > MAX_BYTES:
        raise TaskFileError([_too_big(filename)])
    return _Builder(text, filename).document()


def mark_of(document: Any, loc: Sequence[str | int], *, key: bool = False) -> Mark:
    """The deepest known mark along ``loc`` (e.g. ``("steps", 0, "with", "bring")``).

    With ``key=True`` and a mapping key as the last element, the key's mark rather than its
    value's. Where the path leaves the document, the mark of the nearest enclosing node.
    """
    if not isinstance(document, (YMap, YSeq)):
        return UNKNOWN_MARK
    mark = document.mark
    node: Any = document
    for position, part in enumerate(loc):
        last = position == len(loc) - 1
        if isinstance(node, YMap) and isinstance(part, str) and part in node:
            marks = node.key_marks if key and last else node.value_marks
            mark = marks.get(part, mark)
            node = node[part]
        elif isinstance(node, YSeq) and _is_index(part) and -len(node) <= part < len(node):
            mark = node.item_marks[part]
            node = node[part]
        else:
            break
    return mark


def _is_index(part: object) -> bool:
    return isinstance(part, int) and not isinstance(part, bool)


def _too_big(filename: str) -> Diagnostic:
    return Diagnostic(
        Mark(filename, 1, 1),
        f"the file is too large for a task file (more than {MAX_BYTES // (1024 * 1024)} MiB)",
        hint="split it into a task file and included macro libraries",
    )


def _decode(data: bytes, filename: str) -> str:
    try:
        return data.removeprefix(codecs.BOM_UTF8).decode("utf-8")
    except UnicodeDecodeError as error:
        data = data.removeprefix(codecs.BOM_UTF8)
        start = error.start
        line, col = _line_col(data[:start].decode("utf-8"))
        raise TaskFileError(
            [
                Diagnostic(
                    Mark(filename, line, col),
                    "the file is not UTF-8 text",
                    expected="UTF-8 encoded text",
                    found=f"byte 0x{data[start]:02x} that is not valid UTF-8",
                    hint="save the file as UTF-8",
                )
            ]
        ) from None


@dataclass
class _Anchor:
    value: Any
    size: int
    height: int


@dataclass
class _Open:
    """A mapping or sequence whose end event has not come yet."""

    container: YMap | YSeq
    anchor: str | None
    depth: int
    size: int = 1
    height: int = 1
    key: str | None = None
    key_mark: Mark | None = None
    awaiting_value: bool = False
    first_key_marks: dict[str, Mark] = field(default_factory=dict)


_OPEN_ANCHOR = object()


class _Builder:
    """Turns the parser's events into YMap/YSeq/scalars, checking the language's rules."""

    def __init__(self, text: str, filename: str) -> None:
        self.text = text
        self.filename = filename
        self.diagnostics: list[Diagnostic] = []
        self.anchors: dict[str, _Anchor | object] = {}
        self.nodes = 0

    def mark(self, yaml_mark: Any) -> Mark:
        return Mark(self.filename, yaml_mark.line + 1, yaml_mark.column + 1)

    def fail(self, diagnostic: Diagnostic) -> TaskFileError:
        return TaskFileError([*self.diagnostics, diagnostic])

    def document(self) -> Any:
        try:
            parser = yaml.SafeLoader(self.text)
        except yaml.YAMLError as error:
            raise self.fail(self.yaml_error(error)) from None
        try:
            return self.parse(parser)
        except yaml.YAMLError as error:
            raise self.fail(self.yaml_error(error)) from None
        finally:
            parser.dispose()

    def parse(self, parser: yaml.SafeLoader) -> Any:
        if self.is_blank():
            raise self.fail(self.empty())
        parser.get_event()
        if parser.check_event(events.StreamEndEvent):
            raise self.fail(self.empty())
        start = parser.get_event()
        if start.tags:
            self.diagnostics.append(
                Diagnostic(
                    self.mark(start.start_mark),
                    "tags are not allowed in task files: found a %TAG directive",
                    hint="remove the %TAG line",
                )
            )
        document = self.build(parser)
        parser.get_event()
        if not parser.check_event(events.StreamEndEvent):
            second = parser.peek_event()
            raise self.fail(
                Diagnostic(
                    self.mark(second.start_mark),
                    "a task file holds one YAML document; this is the start of a second one",
                    expected="one document",
                    found="'---' after the first document",
                    hint="put each task in its own file, or remove the '---' line",
                )
            )
        if self.diagnostics:
            raise TaskFileError(self.diagnostics)
        return document

    def is_blank(self) -> bool:
        """True if every line is blank, a comment or a document marker (no content at all)."""
        lines = (line.split("#", 1)[0].strip() for line in self.text.splitlines())
        return all(line in ("", "---", "...") for line in lines)

    def empty(self) -> Diagnostic:
        blank = all(line.strip() in ("", "---", "...") for line in self.text.splitlines())
        what = "the file is empty" if blank else "the file holds only comments"
        return Diagnostic(
            Mark(self.filename, 1, 1),
            f"{what}: there is no YAML document in it",
            expected="a mapping such as 'schema: paperhand/task@1'",
            hint="a task file starts with 'schema: paperhand/task@1'",
        )

    def build(self, parser: yaml.SafeLoader) -> Any:
        stack: list[_Open] = []
        while True:
            event = parser.get_event()
            mark = self.mark(event.start_mark)
            if isinstance(event, (events.MappingStartEvent, events.SequenceStartEvent)):
                self.check_tag(event, mark)
                depth = len(stack) + 1
                if depth > MAX_DEPTH:
                    raise self.fail(self.too_deep(mark))
                self.count(1, mark)
                is_map = isinstance(event, events.MappingStartEvent)
                container = YMap() if is_map else YSeq()
                container.mark = mark
                if event.anchor is not None:
                    self.open_anchor(event.anchor, mark)
                stack.append(_Open(container, event.anchor, depth))
                continue
            if isinstance(event, (events.MappingEndEvent, events.SequenceEndEvent)):
                done = stack.pop()
                if done.anchor is not None:
                    self.anchors[done.anchor] = _Anchor(done.container, done.size, done.height)
                value, size, height = done.container, done.size, done.height
                mark = done.container.mark
                event = None
            elif isinstance(event, events.AliasEvent):
                value, size, height = self.alias(event, mark, len(stack))
            else:
                self.check_tag(event, mark)
                self.count(1, mark)
                value, size, height = self.scalar(event, mark), 1, 0
                if event.anchor is not None:
                    self.define_anchor(event.anchor, mark)
                    self.anchors[event.anchor] = _Anchor(value, 1, 0)
            if not stack:
                return value
            self.attach(stack[-1], value, size, height, mark, event)

    def attach(
        self, parent: _Open, value: Any, size: int, height: int, mark: Mark, event: Any
    ) -> None:
        parent.size += size
        parent.height = max(parent.height, height + 1)
        container = parent.container
        if isinstance(container, YSeq):
            container.append(value)
            container.item_marks.append(mark)
            return
        if not parent.awaiting_value:
            parent.key = self.key(value, mark, event)
            parent.key_mark = mark
            parent.awaiting_value = True
            return
        parent.awaiting_value = False
        key, key_mark = parent.key, parent.key_mark
        if key is None or key_mark is None:
            return
        first = parent.first_key_marks.get(key)
        if first is not None:
            self.diagnostics.append(self.duplicate(key, key_mark, first))
            return
        parent.first_key_marks[key] = key_mark
        container[key] = value
        container.key_marks[key] = key_mark
        container.value_marks[key] = mark

    def key(self, value: Any, mark: Mark, event: Any) -> str | None:
        """The key as text, or None (with a diagnostic) when it is not a valid key."""
        plain = isinstance(event, events.ScalarEvent) and event.style is None
        if isinstance(value, str):
            if plain and value == "<<":
                self.diagnostics.append(
                    Diagnostic(
                        mark,
                        "merge keys ('<<') are not part of the task language",
                        hint="write the keys out, or put the shared part in a macro",
                    )
                )
                return None
            return value
        if plain and event.value == "":
            found, hint = "nothing before ':'", "write the key before the ':'"
        elif plain:
            kind = _describe(value)
            found, hint = f"{kind} {event.value}", f"{_SCALAR_HINT}: '{event.value}':"
        else:
            found = f"a {'mapping' if isinstance(value, dict) else 'list'}"
            hint = "a key is a word or quoted text, never a list or mapping"
            if not isinstance(value, (dict, list)):
                found = _describe(value)
        self.diagnostics.append(
            Diagnostic(mark, "a mapping key must be text", expected="text", found=found, hint=hint)
        )
        return None

    def duplicate(self, key: str, mark: Mark, first: Mark) -> Diagnostic:
        return Diagnostic(
            mark,
            f"duplicate key '{key}' (first at line {first.line}, col {first.col})",
            expected="each key once in a mapping",
            found=f"'{key}' again; it was first set at line {first.line}",
            hint="remove one of them, or merge their values into one",
        )

    def scalar(self, event: events.ScalarEvent, mark: Mark) -> Any:
        text = event.value
        if event.style is not None:
            return text
        return self.resolve_plain(text, mark)

    def resolve_plain(self, text: str, mark: Mark) -> Any:
        if text == "" or _NULL.fullmatch(text):
            return None
        if text in _BOOL:
            return _BOOL[text]
        numeric = _INT.fullmatch(text) or _FLOAT.fullmatch(text)
        if (numeric or _HEX.fullmatch(text) or _OCT.fullmatch(text)) and (
            len(text) > MAX_NUMBER_DIGITS
        ):
            self.diagnostics.append(
                Diagnostic(
                    mark,
                    f"number with more than {MAX_NUMBER_DIGITS} digits",
                    hint=_SCALAR_HINT + " if it is not meant as a number",
                )
            )
            return text
        if _INT.fullmatch(text):
            return int(text)
        if _HEX.fullmatch(text):
            return int(text[2:], 16)
        if _OCT.fullmatch(text):
            return int(text[2:], 8)
        if _FLOAT.fullmatch(text):
            return float(text)
        if _INF.fullmatch(text):
            return -math.inf if text.startswith("-") else math.inf
        if _NAN.fullmatch(text):
            return math.nan
        return text

    def check_tag(self, event: Any, mark: Mark) -> None:
        if event.tag is None:
            return
        tag = event.tag
        if tag.startswith(_YAML_TAG_PREFIX):
            tag = "!!" + tag[len(_YAML_TAG_PREFIX) :]
        self.diagnostics.append(
            Diagnostic(
                mark,
                f"tags are not allowed in task files: found '{tag}'",
                expected="a plain value, list or mapping",
                found=f"the tag '{tag}'",
                hint=_TAG_HINT,
            )
        )

    def open_anchor(self, name: str, mark: Mark) -> None:
        self.define_anchor(name, mark)
        self.anchors[name] = _OPEN_ANCHOR

    def define_anchor(self, name: str, mark: Mark) -> None:
        if name in self.anchors:
            raise self.fail(
                Diagnostic(
                    mark,
                    f"anchor '&{name}' is defined twice",
                    hint="give each anchor its own name",
                )
            )

    def alias(self, event: events.AliasEvent, mark: Mark, depth: int) -> tuple[Any, int, int]:
        name = event.anchor
        anchor = self.anchors.get(name)
        if anchor is None:
            raise self.fail(
                Diagnostic(
                    mark,
                    f"alias '*{name}' refers to no anchor",
                    expected=f"an anchor '&{name}' earlier in the file",
                    hint="define the anchor before using it, or fix the name",
                )
            )
        if not isinstance(anchor, _Anchor):
            raise self.fail(
                Diagnostic(
                    mark,
                    f"alias '*{name}' is inside the node it refers to (a recursive alias)",
                    hint="an alias may only refer to a node that is already complete",
                )
            )
        if depth + anchor.height > MAX_DEPTH:
            raise self.fail(self.too_deep(mark))
        self.count(anchor.size, mark, alias=name)
        return _copy(anchor.value), anchor.size, anchor.height

    def count(self, nodes: int, mark: Mark, alias: str | None = None) -> None:
        self.nodes += nodes
        if self.nodes <= MAX_NODES:
            return
        if alias is not None:
            message = f"the aliases expand to more than {MAX_NODES} values (at '*{alias}')"
            hint = "each alias copies its anchor's content; use fewer aliases, or a macro"
        else:
            message = f"the document holds more than {MAX_NODES} values"
            hint = "split it into a task file and included macro libraries"
        raise self.fail(Diagnostic(mark, message, hint=hint))

    def too_deep(self, mark: Mark) -> Diagnostic:
        return Diagnostic(
            mark,
            f"the document is nested more than {MAX_DEPTH} levels deep",
            hint="flatten the structure, or move nested parts into macros",
        )

    def yaml_error(self, error: yaml.YAMLError) -> Diagnostic:
        if isinstance(error, yaml.reader.ReaderError):
            return self.reader_error(error)
        if not isinstance(error, yaml.MarkedYAMLError):
            return Diagnostic(Mark(self.filename, 1, 1), f"YAML syntax error: {error}")
        yaml_mark = error.problem_mark or error.context_mark
        mark = self.mark(yaml_mark) if yaml_mark is not None else Mark(self.filename, 1, 1)
        problem = error.problem or error.context or "cannot parse"
        context = ""
        if error.context and error.context_mark is not None and error.problem_mark is not None:
            where = self.mark(error.context_mark)
            context = f"{error.context} that starts at line {where.line}, col {where.col}"
        return Diagnostic(
            mark,
            f"YAML syntax error: {_friendly(problem)}",
            found=context,
            hint=_syntax_hint(problem),
        )

    def reader_error(self, error: yaml.reader.ReaderError) -> Diagnostic:
        line, col = _line_col(self.text[: max(0, error.position)])
        character = error.character
        code = ord(character) if isinstance(character, str) else int(character)
        return Diagnostic(
            Mark(self.filename, line, col),
            f"the file contains the character U+{code:04X}, which YAML does not allow",
            expected="printable text",
            found=f"U+{code:04X}",
            hint='remove it; write control characters in double quotes as escapes, e.g. "\\t"',
        )


_LINE_BREAK = re.compile(r"\r\n|[\r\n\x85\u2028\u2029]")


def _line_col(before: str) -> tuple[int, int]:
    """1-based line and column just after ``before``, counting line breaks as PyYAML does."""
    breaks = list(_LINE_BREAK.finditer(before))
    line_start = breaks[-1].end() if breaks else 0
    return len(breaks) + 1, len(before) - line_start + 1


def _copy(value: Any) -> Any:
    """A fresh copy of an anchored value, so that aliases never share mutable containers."""
    if isinstance(value, YMap):
        copy = YMap((key, _copy(item)) for key, item in value.items())
        copy.mark = value.mark
        copy.key_marks = dict(value.key_marks)
        copy.value_marks = dict(value.value_marks)
        return copy
    if isinstance(value, YSeq):
        copy_seq = YSeq(_copy(item) for item in value)
        copy_seq.mark = value.mark
        copy_seq.item_marks = list(value.item_marks)
        return copy_seq
    return value


def _describe(value: Any) -> str:
    if value is None:
        return "the null value"
    if isinstance(value, bool):
        return "the boolean"
    if isinstance(value, (int, float)):
        return "the number"
    return type(value).__name__


_TOKEN_NAMES = {
    "found character '\\t' that cannot start any token": "a tab where YAML expects indentation",
    "'?'": "a key",
    "'-'": "a list item '-'",
    "'<block end>'": "the end of the indented block",
    "<block end>": "the end of the indented block",
    "'<block mapping start>'": "a new mapping",
    "'<block sequence start>'": "a new list",
    "'<stream end>'": "the end of the file",
    "'<scalar>'": "a value",
}


def _friendly(problem: str) -> str:
    for token, name in _TOKEN_NAMES.items():
        problem = problem.replace(token, name)
    return problem


_SYNTAX_HINTS = (
    ("mapping values are not allowed", "quote a value that contains ': ', or fix the indentation"),
    ("'\\t' that cannot start", "indent with spaces: YAML does not allow tabs for indentation"),
    ("could not find expected ':'", "each line of a mapping is 'key: value'"),
    ("expected <block end>", "the indentation does not line up with the lines above"),
    ("expected ',' or ']'", "close the list with ']' (or separate its items with ',')"),
    ("expected ',' or '}'", "close the mapping with '}' (or separate its items with ',')"),
    ("unexpected end of stream", "a quote or bracket is not closed"),
    ("cannot start any token", "quote the value: this character cannot start plain text"),
    ("found undefined tag handle", "tags are not allowed in task files; remove it"),
)


def _syntax_hint(problem: str) -> str:
    for needle, hint in _SYNTAX_HINTS:
        if needle in problem:
            return hint
    return ""
