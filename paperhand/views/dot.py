"""Graphviz DOT of a compiled tree: one numbered node per behaviour, every label quoted, so
that names with ``": "``, quotes or repeats never merge nodes."""

from __future__ import annotations

import py_trees

_COMPOSITE = {"shape": "box", "style": "filled", "fillcolor": "orange"}
_LEAF = {"shape": "ellipse", "style": "filled", "fillcolor": "gray"}


def quoted(text: str) -> str:
    """``text`` as a DOT string literal."""
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def dot_source(root: py_trees.behaviour.Behaviour) -> str:
    lines = ["digraph tree {", "ordering=out;", 'node [fontname="Helvetica", fontsize=9];']
    counter = iter(range(1_000_000))

    def visit(node: py_trees.behaviour.Behaviour) -> str:
        ident = f"n{next(counter)}"
        style = _COMPOSITE if node.children else _LEAF
        attrs = ", ".join(f"{k}={v}" for k, v in style.items())
        lines.append(f"{ident} [label={quoted(node.name)}, {attrs}];")
        for child in node.children:
            lines.append(f"{ident} -> {visit(child)};")
        return ident

    visit(root)
    lines.append("}")
    return "\n".join(lines) + "\n"
