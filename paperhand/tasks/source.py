"""Safe, source-mapped YAML loading for task files.

The document is built from PyYAML's event stream (``yaml.SafeLoader`` as parser only): nothing
is ever constructed from a tag, so loading cannot execute code. Mappings and sequences come back
as :class:`YMap` / :class:`YSeq`, which remember where they and their parts are in the text.
Scalars follow YAML 1.2's core schema: only ``true``/``false`` are booleans, so ``yes``/``no``/
``on``/``off`` stay text. Every problem becomes a :class:`Diagnostic` in a :class:`TaskFileError`.

What is refused, and the words of each refusal, are in :mod:`paperhand.tasks.yaml_refusals`.
Tags, bad and duplicate keys and over-long numbers are collected and reported together; any other
refusal stops the load. The limits below are counted after alias expansion, so an alias bomb
stops after at most MAX_NODES copies.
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

from paperhand.tasks import yaml_refusals as refusal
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
        raise TaskFileError([refusal.too_big(filename, MAX_BYTES)])
    text = _decode(data, filename)
    return load_text(text, filename), text


def load_text(text: str, filename: str) -> Any:
    """Load one YAML document from ``text``; ``filename`` is used in the marks."""
    if len(text) > MAX_BYTES:
        raise TaskFileError([refusal.too_big(filename, MAX_BYTES)])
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


def _decode(data: bytes, filename: str) -> str:
    try:
        return data.removeprefix(codecs.BOM_UTF8).decode("utf-8")
    except UnicodeDecodeError as error:
        data = data.removeprefix(codecs.BOM_UTF8)
        raise TaskFileError([refusal.not_utf8(data, error, filename)]) from None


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
            raise self.fail(refusal.syntax_error(error, self.text, self.filename)) from None
        try:
            return self.parse(parser)
        except yaml.YAMLError as error:
            raise self.fail(refusal.syntax_error(error, self.text, self.filename)) from None
        finally:
            parser.dispose()

    def parse(self, parser: yaml.SafeLoader) -> Any:
        if refusal.is_blank(self.text):
            raise self.fail(refusal.empty(self.text, self.filename))
        parser.get_event()
        if parser.check_event(events.StreamEndEvent):
            raise self.fail(refusal.empty(self.text, self.filename))
        start = parser.get_event()
        if start.tags:
            self.diagnostics.append(refusal.tag_directive(self.mark(start.start_mark)))
        document = self.build(parser)
        parser.get_event()
        if not parser.check_event(events.StreamEndEvent):
            second = parser.peek_event()
            raise self.fail(refusal.second_document(self.mark(second.start_mark)))
        if self.diagnostics:
            raise TaskFileError(self.diagnostics)
        return document

    def build(self, parser: yaml.SafeLoader) -> Any:
        stack: list[_Open] = []
        while True:
            event = parser.get_event()
            mark = self.mark(event.start_mark)
            if isinstance(event, (events.MappingStartEvent, events.SequenceStartEvent)):
                self.check_tag(event, mark)
                depth = len(stack) + 1
                if depth > MAX_DEPTH:
                    raise self.fail(refusal.too_deep(mark, MAX_DEPTH))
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
            self.diagnostics.append(refusal.duplicate_key(key, key_mark, first))
            return
        parent.first_key_marks[key] = key_mark
        container[key] = value
        container.key_marks[key] = key_mark
        container.value_marks[key] = mark

    def key(self, value: Any, mark: Mark, event: Any) -> str | None:
        """The key as text, or None (with a diagnostic) when it is not a valid key."""
        problem = refusal.key(value, mark, event)
        if problem is not None:
            self.diagnostics.append(problem)
            return None
        return value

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
            self.diagnostics.append(refusal.too_many_digits(mark, MAX_NUMBER_DIGITS))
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
        problem = refusal.tag(event, mark)
        if problem is not None:
            self.diagnostics.append(problem)

    def open_anchor(self, name: str, mark: Mark) -> None:
        self.define_anchor(name, mark)
        self.anchors[name] = _OPEN_ANCHOR

    def define_anchor(self, name: str, mark: Mark) -> None:
        if name in self.anchors:
            raise self.fail(refusal.anchor_twice(name, mark))

    def alias(self, event: events.AliasEvent, mark: Mark, depth: int) -> tuple[Any, int, int]:
        name = event.anchor
        anchor = self.anchors.get(name)
        if anchor is None:
            raise self.fail(refusal.undefined_alias(name, mark))
        if not isinstance(anchor, _Anchor):
            raise self.fail(refusal.recursive_alias(name, mark))
        if depth + anchor.height > MAX_DEPTH:
            raise self.fail(refusal.too_deep(mark, MAX_DEPTH))
        self.count(anchor.size, mark, alias=name)
        return _copy(anchor.value), anchor.size, anchor.height

    def count(self, nodes: int, mark: Mark, alias: str | None = None) -> None:
        self.nodes += nodes
        if self.nodes > MAX_NODES:
            raise self.fail(refusal.too_many_nodes(mark, MAX_NODES, alias))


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
