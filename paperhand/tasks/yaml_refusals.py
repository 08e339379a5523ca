"""What the task-file loader refuses, and how each refusal is worded.

Refused: text that is not UTF-8 or holds control characters, files with no content, syntax
errors, a second document, any tag, non-text keys, merge keys (``<<``), duplicate keys, undefined,
redefined or recursive anchors, and documents past the loader's limits.

The rules that need only the text or one event (blank files, tags, keys) are checked here. The
rest need the state of the document being built, so :mod:`paperhand.tasks.source` checks them
and asks here for the :class:`Diagnostic`. Limits are passed in rather than read from
``source``, so that they stay defined (and adjustable) in one place.
"""

from __future__ import annotations

import re
from typing import Any

import yaml
from yaml import events

from paperhand.tasks.diagnostics import Diagnostic, Mark

_SCALAR_HINT = "quote it to make it text"
_YAML_TAG_PREFIX = "tag:yaml.org,2002:"
_TAG_HINT = (
    "remove the tag: values are plain text, numbers, true/false, lists and mappings; "
    "quote a value to make it text"
)


def not_utf8(data: bytes, error: UnicodeDecodeError, filename: str) -> Diagnostic:
    """``data`` is what was decoded (without the BOM), so that ``error.start`` points into it."""
    start = error.start
    line, col = _line_col(data[:start].decode("utf-8"))
    return Diagnostic(
        Mark(filename, line, col),
        "the file is not UTF-8 text",
        expected="UTF-8 encoded text",
        found=f"byte 0x{data[start]:02x} that is not valid UTF-8",
        hint="save the file as UTF-8",
    )


def too_big(filename: str, max_bytes: int) -> Diagnostic:
    return Diagnostic(
        Mark(filename, 1, 1),
        f"the file is too large for a task file (more than {max_bytes // (1024 * 1024)} MiB)",
        hint="split it into a task file and included macro libraries",
    )


def is_blank(text: str) -> bool:
    """True if every line is blank, a comment or a document marker (no content at all)."""
    lines = (line.split("#", 1)[0].strip() for line in text.splitlines())
    return all(line in ("", "---", "...") for line in lines)


def empty(text: str, filename: str) -> Diagnostic:
    blank = all(line.strip() in ("", "---", "...") for line in text.splitlines())
    what = "the file is empty" if blank else "the file holds only comments"
    return Diagnostic(
        Mark(filename, 1, 1),
        f"{what}: there is no YAML document in it",
        expected="a mapping such as 'schema: paperhand/task@1'",
        hint="a task file starts with 'schema: paperhand/task@1'",
    )


def tag_directive(mark: Mark) -> Diagnostic:
    return Diagnostic(
        mark,
        "tags are not allowed in task files: found a %TAG directive",
        hint="remove the %TAG line",
    )


def second_document(mark: Mark) -> Diagnostic:
    return Diagnostic(
        mark,
        "a task file holds one YAML document; this is the start of a second one",
        expected="one document",
        found="'---' after the first document",
        hint="put each task in its own file, or remove the '---' line",
    )


def tag(event: Any, mark: Mark) -> Diagnostic | None:
    """The refusal of the node's tag, or None when it has none."""
    if event.tag is None:
        return None
    name = event.tag
    if name.startswith(_YAML_TAG_PREFIX):
        name = "!!" + name[len(_YAML_TAG_PREFIX) :]
    return Diagnostic(
        mark,
        f"tags are not allowed in task files: found '{name}'",
        expected="a plain value, list or mapping",
        found=f"the tag '{name}'",
        hint=_TAG_HINT,
    )


def key(value: Any, mark: Mark, event: Any) -> Diagnostic | None:
    """The refusal of a mapping key, or None when it is valid text.

    ``event`` is the key's scalar event, or None when the key was a mapping or list.
    """
    plain = isinstance(event, events.ScalarEvent) and event.style is None
    if isinstance(value, str):
        if plain and value == "<<":
            return Diagnostic(
                mark,
                "merge keys ('<<') are not part of the task language",
                hint="write the keys out, or put the shared part in a macro",
            )
        return None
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
    return Diagnostic(mark, "a mapping key must be text", expected="text", found=found, hint=hint)


def duplicate_key(name: str, mark: Mark, first: Mark) -> Diagnostic:
    return Diagnostic(
        mark,
        f"duplicate key '{name}' (first at line {first.line}, col {first.col})",
        expected="each key once in a mapping",
        found=f"'{name}' again; it was first set at line {first.line}",
        hint="remove one of them, or merge their values into one",
    )


def anchor_twice(name: str, mark: Mark) -> Diagnostic:
    return Diagnostic(
        mark,
        f"anchor '&{name}' is defined twice",
        hint="give each anchor its own name",
    )


def undefined_alias(name: str, mark: Mark) -> Diagnostic:
    return Diagnostic(
        mark,
        f"alias '*{name}' refers to no anchor",
        expected=f"an anchor '&{name}' earlier in the file",
        hint="define the anchor before using it, or fix the name",
    )


def recursive_alias(name: str, mark: Mark) -> Diagnostic:
    return Diagnostic(
        mark,
        f"alias '*{name}' is inside the node it refers to (a recursive alias)",
        hint="an alias may only refer to a node that is already complete",
    )


def too_many_digits(mark: Mark, max_digits: int) -> Diagnostic:
    return Diagnostic(
        mark,
        f"number with more than {max_digits} digits",
        hint=_SCALAR_HINT + " if it is not meant as a number",
    )


def too_many_nodes(mark: Mark, max_nodes: int, alias: str | None) -> Diagnostic:
    """``alias`` names the alias whose expansion went past the limit, if one did."""
    if alias is not None:
        message = f"the aliases expand to more than {max_nodes} values (at '*{alias}')"
        hint = "each alias copies its anchor's content; use fewer aliases, or a macro"
    else:
        message = f"the document holds more than {max_nodes} values"
        hint = "split it into a task file and included macro libraries"
    return Diagnostic(mark, message, hint=hint)


def too_deep(mark: Mark, max_depth: int) -> Diagnostic:
    return Diagnostic(
        mark,
        f"the document is nested more than {max_depth} levels deep",
        hint="flatten the structure, or move nested parts into macros",
    )


def syntax_error(error: yaml.YAMLError, text: str, filename: str) -> Diagnostic:
    """PyYAML's error, in the words and 1-based positions of the other diagnostics."""
    if isinstance(error, yaml.reader.ReaderError):
        return _reader_error(error, text, filename)
    if not isinstance(error, yaml.MarkedYAMLError):
        return Diagnostic(Mark(filename, 1, 1), f"YAML syntax error: {error}")
    yaml_mark = error.problem_mark or error.context_mark
    mark = _mark(yaml_mark, filename) if yaml_mark is not None else Mark(filename, 1, 1)
    problem = error.problem or error.context or "cannot parse"
    context = ""
    if error.context and error.context_mark is not None and error.problem_mark is not None:
        where = _mark(error.context_mark, filename)
        context = f"{error.context} that starts at line {where.line}, col {where.col}"
    return Diagnostic(
        mark,
        f"YAML syntax error: {_friendly(problem)}",
        found=context,
        hint=_syntax_hint(problem),
    )


def _reader_error(error: yaml.reader.ReaderError, text: str, filename: str) -> Diagnostic:
    line, col = _line_col(text[: max(0, error.position)])
    character = error.character
    code = ord(character) if isinstance(character, str) else int(character)
    return Diagnostic(
        Mark(filename, line, col),
        f"the file contains the character U+{code:04X}, which YAML does not allow",
        expected="printable text",
        found=f"U+{code:04X}",
        hint='remove it; write control characters in double quotes as escapes, e.g. "\\t"',
    )


def _mark(yaml_mark: Any, filename: str) -> Mark:
    return Mark(filename, yaml_mark.line + 1, yaml_mark.column + 1)


_LINE_BREAK = re.compile(r"\r\n|[\r\n\x85\u2028\u2029]")


def _line_col(before: str) -> tuple[int, int]:
    """1-based line and column just after ``before``, counting line breaks as PyYAML does."""
    breaks = list(_LINE_BREAK.finditer(before))
    line_start = breaks[-1].end() if breaks else 0
    return len(breaks) + 1, len(before) - line_start + 1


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
