"""The rooms' import rules (DESIGN.md), checked over the package source with ``ast``.

An import counts wherever it stands (module level or inside a function) and reaches every
module it imports in turn, so going through ``paperhand.catalog`` or ``paperhand.session``
counts as importing ``world/``.
"""

from __future__ import annotations

import ast
from functools import cache
from pathlib import Path

import pytest

import paperhand

ROOT = Path(paperhand.__file__).parent

ABOVE_ROBOTS = ("paperhand.world", "paperhand.perception", "paperhand.behaviours",
                "paperhand.tasks")
FORBIDDEN = {
    "paperhand.behaviours": ("paperhand.world",),
    "paperhand.perception": ("paperhand.world", "paperhand.behaviours", "paperhand.tasks"),
    "paperhand.tasks": ("paperhand.world",),
    "paperhand.world": ("paperhand.perception", "paperhand.behaviours", "paperhand.tasks"),
    "paperhand.robots": ABOVE_ROBOTS,
}


def _module_name(path: Path) -> str:
    parts = path.relative_to(ROOT.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {_module_name(p): p for p in ROOT.rglob("*.py")}


def _within(module: str, room: str) -> bool:
    return module == room or module.startswith(room + ".")


def _with_parents(name: str) -> set[str]:
    """Importing ``a.b.c`` runs ``a/__init__`` and ``a/b/__init__`` too."""
    parts = name.split(".")
    return {".".join(parts[:i]) for i in range(1, len(parts) + 1)} & set(MODULES)


@cache
def direct_imports(module: str) -> frozenset[str]:
    path = MODULES[module]
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    found: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            for alias in node.names:
                found |= _with_parents(alias.name)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join([*anchor, *([base] if base else [])])
            found |= _with_parents(base)
            for alias in node.names:
                found |= _with_parents(f"{base}.{alias.name}")
    return frozenset(found - {module})


def import_chain(start: str, room: str) -> list[str] | None:
    """The shortest chain of imports from ``start`` into ``room``, or None."""
    seen = {start: [start]}
    queue = [start]
    while queue:
        module = queue.pop(0)
        for imported in sorted(direct_imports(module)):
            if imported in seen:
                continue
            chain = [*seen[module], imported]
            if _within(imported, room):
                return chain
            seen[imported] = chain
            queue.append(imported)
    return None


@pytest.mark.parametrize(("room", "banned"),
                         [(room, banned) for room, rooms in FORBIDDEN.items() for banned in rooms])
def test_room_does_not_import_what_it_must_not(room: str, banned: str) -> None:
    broken = {}
    for module in sorted(m for m in MODULES if _within(m, room)):
        chain = import_chain(module, banned)
        if chain:
            broken[module] = " -> ".join(chain)
    assert not broken, f"{room} must not import {banned}:\n" + "\n".join(broken.values())


def test_the_checker_sees_imports_through_other_modules() -> None:
    chain = import_chain("paperhand.session", "paperhand.world")
    assert chain is not None and chain[0] == "paperhand.session"
    assert import_chain("paperhand.catalog", "paperhand.world") is not None
    assert import_chain("paperhand.robots.interface", "paperhand.world") is None


def test_robot_backends_live_with_the_robots() -> None:
    assert "paperhand.robots.origami_robot" in MODULES
    assert "paperhand.robots.mujoco_handarm" in MODULES
    backends = [m for m in MODULES if _within(m, "paperhand.world")
                and "HandArm)" in MODULES[m].read_text()]
    assert not backends, f"a HandArm backend among the worlds: {backends}"


def test_behaviours_use_nothing_of_the_robot_but_the_interface():
    from paperhand.robots.interface import HandArm

    interface = {n for n in dir(HandArm) if not n.startswith("_")}
    reached = set()
    for module, path in MODULES.items():
        if not _within(module, "paperhand.behaviours"):
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if not isinstance(node, ast.Attribute):
                continue
            owner = node.value
            name = owner.attr if isinstance(owner, ast.Attribute) else getattr(owner, "id", "")
            if name == "robot" and node.attr not in interface:
                reached.add(f"{module}: robot.{node.attr}")
    assert not reached, sorted(reached)
