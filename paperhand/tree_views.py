"""Render a compiled tree as text (py_trees' own unicode/ascii views), Graphviz, or XML."""

from __future__ import annotations

import shutil
import subprocess

import py_trees

FORMATS = ("unicode", "ascii", "dot", "svg", "png", "btcpp-xml")


def render_tree(tree: py_trees.trees.BehaviourTree, format: str) -> str | bytes:
    """The tree in ``format``; raises ValueError with a fix for unknown or unavailable formats."""
    root = tree.root
    if format == "unicode":
        return py_trees.display.unicode_tree(root)
    if format == "ascii":
        return py_trees.display.ascii_tree(root)
    if format == "btcpp-xml":
        from paperhand.behaviours.registry import specs
        from paperhand.views.btcpp import to_btcpp_xml

        return to_btcpp_xml(tree, specs())
    if format in ("dot", "svg", "png"):
        dot = py_trees.display.dot_tree(root).to_string()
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
