"""Errors in task files: where (file:line:col), what was expected, what was found, the fix.

Every problem the task language finds becomes a :class:`Diagnostic`; a file's problems are
collected and raised together as one :class:`TaskFileError`, so a user sees them all at once.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from paperhand.names import did_you_mean

__all__ = ["Diagnostic", "Mark", "TaskFileError", "did_you_mean"]


@dataclass(frozen=True, order=True)
class Mark:
    """A position in a source file; ``line`` and ``col`` count from 1."""

    file: str
    line: int
    col: int

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.col}"


@dataclass(frozen=True)
class Diagnostic:
    mark: Mark
    message: str
    expected: str = ""
    found: str = ""
    hint: str = ""

    def __str__(self) -> str:
        parts = [f"{self.mark}: error: {self.message}"]
        if self.expected:
            parts.append(f"  expected: {self.expected}")
        if self.found:
            parts.append(f"  found:    {self.found}")
        if self.hint:
            parts.append(f"  hint:     {self.hint}")
        return "\n".join(parts)


class TaskFileError(Exception):
    """One or more problems in task files; ``str()`` lists them all, sorted by position."""

    def __init__(self, diagnostics: Iterable[Diagnostic]) -> None:
        self.diagnostics = sorted(set(diagnostics), key=lambda d: (d.mark, d.message))
        super().__init__("\n".join(str(d) for d in self.diagnostics))
