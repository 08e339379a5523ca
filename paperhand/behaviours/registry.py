"""The registry: YAML name -> behaviour class and its typed parameter model.

Every primitive and condition registers itself where it is defined, with the decorators
:func:`primitive` and :func:`condition`. The task language validates ``with:`` blocks against
``spec.params``; the compiler instantiates ``spec.behaviour(name, params)``; ``paperhand
primitives`` lists the specs. Parameter fields carry their unit in the key (``stroke_mm``) or
in ``json_schema_extra={"unit": ...}``.
"""

from __future__ import annotations

from collections.abc import Callable, Collection
from dataclasses import dataclass
from typing import Any, Literal

import py_trees

from paperhand.params import ColourName, MarkedPoint, Params, PointName

__all__ = ["ColourName", "MarkedPoint", "NodeSpec", "Params", "PointName", "condition", "primitive",
           "specs"]


Kind = Literal["primitive", "condition"]


@dataclass(frozen=True)
class NodeSpec:
    name: str
    kind: Kind
    behaviour: type[py_trees.behaviour.Behaviour]
    params: type[Params]
    summary: str
    robots: tuple[str, ...] = ()
    primary: str | None = None
    label: Callable[[Any], str] | None = None

    @property
    def implemented(self) -> bool:
        """False for a behaviour that is declared (its parameters are known) but not written yet."""
        return bool(getattr(self.behaviour, "implemented", True))

    def implemented_on(self, robots: Collection[str]) -> list[str]:
        """The robots among ``robots`` on which this behaviour runs."""
        if not self.implemented:
            return []
        return [r for r in robots if not self.robots or r in self.robots]

    def display_name(self, params: Params) -> str:
        """``valley_fold[C→A]``-style names so that tree views read like the diagram."""
        return f"{self.name}[{self.label(params)}]" if self.label else self.name


REGISTRY: dict[str, NodeSpec] = {}


def _register(spec: NodeSpec) -> None:
    if spec.name in REGISTRY and REGISTRY[spec.name].behaviour is not spec.behaviour:
        raise ValueError(f"two behaviours registered as {spec.name!r}")
    REGISTRY[spec.name] = spec


def _summary(cls: type) -> str:
    doc = (cls.__doc__ or "").strip()
    return doc.splitlines()[0] if doc else ""


def primitive(
    name: str,
    params: type[Params],
    *,
    robots: tuple[str, ...] = (),
    label: Callable[[Any], str] | None = None,
) -> Callable[[type], type]:
    """Register a motion primitive under its YAML name."""

    def wrap(cls: type) -> type:
        _register(NodeSpec(name, "primitive", cls, params, _summary(cls), robots, None, label))
        return cls

    return wrap


def condition(
    name: str,
    params: type[Params],
    *,
    primary: str | None = None,
    robots: tuple[str, ...] = (),
    label: Callable[[Any], str] | None = None,
) -> Callable[[type], type]:
    """Register a feedback condition; ``primary`` is the field set by the short form.

    With ``primary="points"``, ``{coincide: [C, A], within_mm: 5}`` means
    ``points=[C, A], within_mm=5``.
    """

    def wrap(cls: type) -> type:
        _register(NodeSpec(name, "condition", cls, params, _summary(cls), robots, primary, label))
        return cls

    return wrap


def specs() -> dict[str, NodeSpec]:
    """All registered specs, with the shipped behaviours imported."""
    import paperhand.behaviours.library  # noqa: F401  (registers the shipped behaviours)

    return dict(sorted(REGISTRY.items()))
