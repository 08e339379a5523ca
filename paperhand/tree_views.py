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


def _value(value: object) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_value(v) for v in value) + "]"
    return f"{value:g}" if isinstance(value, float) else str(value)


def details(node: py_trees.behaviour.Behaviour) -> str:
    """What the name leaves out: the parameters the task set, a loop's bounds."""
    from paperhand.behaviours.repeat_until import RepeatUntil

    if isinstance(node, RepeatUntil):
        count = f"count {node.count}, " if node.count is not None else ""
        return f"  ({count}at most {node.max_iterations})"
    params = getattr(node, "params", None)
    fields_set = getattr(params, "model_fields_set", None)
    if not fields_set:
        return ""
    shown = [f"{name}={_value(getattr(params, name))}" for name in type(params).model_fields
             if name in fields_set]
    return f"  ({', '.join(shown)})"


def is_macro_call(node: py_trees.behaviour.Behaviour) -> bool:
    """A macro call compiles to a sequence whose steps are named ``CALL / step``."""
    return bool(node.children) and all(
        child.name.startswith(f"{node.name} / ") for child in node.children)


def text_tree(root: py_trees.behaviour.Behaviour, symbols: dict[str, str],
              pure_ascii: bool = False, depth: int | None = None,
              collapse: bool = False) -> str:
    """py_trees' text view, with symbols for paperhand's own composites too, each node's
    parameters and bounds; ``depth`` levels at most, macro calls folded with ``collapse``."""
    lines: list[str] = []

    def visit(node: py_trees.behaviour.Behaviour, level: int) -> None:
        text = node.name + details(node)
        folded = node.children and ((collapse and is_macro_call(node)) or
                                    (depth is not None and level >= depth))
        if folded:
            text += f"  [{sum(1 for _ in node.iterate()) - 1} nodes folded]"
        text = ascii_text(text) if pure_ascii else text
        lines.append(f"{'    ' * level}{symbols[_kind(node)]} {text}")
        if not folded:
            for child in node.children:
                visit(child, level + 1)

    visit(root, 0)
    return "\n".join(lines)


def render_tree(tree: py_trees.trees.BehaviourTree, format: str,
                timeout_s: float | None = None, depth: int | None = None,
                collapse: bool = False) -> str | bytes:
    """The tree in ``format``; raises ValueError with a fix for unknown or unavailable formats.

    ``timeout_s``: the task's own bound, which the BehaviorTree.CPP export carries; ``depth``
    and ``collapse`` fold the text views."""
    root = tree.root
    if format == "unicode":
        return text_tree(root, _UNICODE, depth=depth, collapse=collapse)
    if format == "ascii":
        return text_tree(root, _ASCII, pure_ascii=True, depth=depth, collapse=collapse)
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
