"""Suggestions for misspelt names, shared by every layer that refuses a name."""

from __future__ import annotations

import difflib
from collections.abc import Iterable


def did_you_mean(word: str, choices: Iterable[str]) -> str:
    """A "did you mean 'x'?" hint, or a list of the valid choices when nothing is close."""
    options = sorted(set(choices))
    same = [o for o in options if o.casefold() == word.casefold()]
    if same:
        return f"did you mean '{same[0]}'? (names are case-sensitive)"
    close = difflib.get_close_matches(word, options, n=1, cutoff=0.6)
    if close:
        return f"did you mean '{close[0]}'?"
    if not options:
        return ""
    shown = ", ".join(options[:12]) + (", ..." if len(options) > 12 else "")
    return f"choose one of: {shown}"
