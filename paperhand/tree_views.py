"""Render a compiled tree as text (py_trees' own unicode/ascii views), Graphviz, or XML."""

from __future__ import annotations

import shutil
import subprocess
import unicodedata

import py_trees

from paperhand.views.dot import dot_source

FORMATS = ("unicode", "ascii", "dot", "svg", "png", "btcpp-xml")

_UNICODE = {"sequence": "{-}", "selector": "{o}", "parallel": "/_/", "decorator": "-^-",
            "repeat": "{⟳}", "guard": "{⊢}", "not": "¬", "all": "∧", "any": "∨", "leaf": "-->",
            "condition": "-?-"}
_ASCII = {**_UNICODE, "repeat": "{R}", "guard": "{G}", "not": "!", "all": "&", "any": "|"}


def _kind(node: py_trees.behaviour.Behaviour) -> str:
    from paperhand.behaviours.base import Condition
    from paperhand.behaviours.guard import Guard
    from paperhand.behaviours.logic import All, Any, Not
    from paperhand.behaviours.repeat_until import RepeatUntil

    for cls, kind in ((Condition, "condition"), (RepeatUntil, "repeat"), (Guard, "guard"), (Not, "not"), (All, "all"),
                      (Any, "any"), (py_trees.composites.Sequence, "sequence"),
                      (py_trees.composites.Selector, "selector"),
                      (py_trees.composites.Parallel, "parallel"),
                      (py_trees.decorators.Decorator, "decorator")):
        if isinstance(node, cls):
            return kind
    return "leaf"


_TO_ASCII = str.maketrans({"→": "->", "←": "<-", "≤": "<=", "≥": ">=", "×": "x", "≠": "!=",
                           "µ": "u", "°": "deg", "—": "-", "–": "-", "⟳": "R", "¬": "!",
                           "∧": "&", "∨": "|", "σ": "sigma", "μ": "mu"})


def ascii_text(text: str) -> str:
    """``text`` in pure ASCII: known symbols spelt out, accents dropped, the rest as ``?``."""
    spelt = unicodedata.normalize("NFKD", text.translate(_TO_ASCII))
    return "".join(c for c in spelt if not unicodedata.combining(c)).encode(
        "ascii", "replace").decode()


def text_tree(root: py_trees.behaviour.Behaviour, symbols: dict[str, str],
              pure_ascii: bool = False) -> str:
    """py_trees' text view, with symbols for paperhand's own composites too."""
    lines: list[str] = []

    def visit(node: py_trees.behaviour.Behaviour, depth: int) -> None:
        name = ascii_text(node.name) if pure_ascii else node.name
        lines.append(f"{'    ' * depth}{symbols[_kind(node)]} {name}")
        for child in node.children:
            visit(child, depth + 1)

    visit(root, 0)
    return "\n".join(lines)


def render_tree(tree: py_trees.trees.BehaviourTree, format: str,
                timeout_s: float | None = None) -> str | bytes:
    """The tree in ``format``; raises ValueError with a fix for unknown or unavailable formats.

    ``timeout_s``: the task's own bound, which the BehaviorTree.CPP export carries."""
    root = tree.root
    if format == "unicode":
        return text_tree(root, _UNICODE)
    if format == "ascii":
        return text_tree(root, _ASCII, pure_ascii=True)
    if format == "btcpp-xml":
        from paperhand.behaviours.registry import specs
        from paperhand.views.btcpp import to_btcpp_xml

        return to_btcpp_xml(tree, specs(), timeout_s)
    if format in ("dot", "svg", "png"):
        dot = dot_source(root)
        if format == "dot":
            return dot
        program = shutil.which("dot")
        if program is None:
            raise ValueError(
                f"--format {format} needs Graphviz's `dot`, which is not installed "
                "(apt-get install graphviz); --format dot writes the source instead"
            )
        done = subprocess.run([program, f"-T{format}"], input=dot.encode(), capture_output=True,
                              check=False)
        if done.returncode != 0:
            raise ValueError(f"dot failed: {done.stderr.decode(errors='replace').strip()}")
        return done.stdout if format == "png" else done.stdout.decode()
    raise ValueError(f"unknown format '{format}'; choose one of: {', '.join(FORMATS)}")
