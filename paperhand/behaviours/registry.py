"""The registry: YAML name -> behaviour class and its typed parameter model.

Every primitive and condition registers itself where it is defined, with the decorators
:func:`primitive` and :func:`condition`. The task language validates ``with:`` blocks against
``spec.params``; the compiler instantiates ``spec.behaviour(name, params)``; ``paperhand
primitives`` lists the specs. Parameter fields carry their unit in the key (``stroke_mm``) or
in ``json_schema_extra={"unit": ...}``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Annotated, Any, Literal

import py_trees
from pydantic import AfterValidator, ValidationInfo
from pydantic_core import PydanticCustomError

from paperhand.names import did_you_mean
from paperhand.params import Params


def _check_name(kind: str, context_key: str) -> Callable[[str, ValidationInfo], str]:
    def check(value: str, info: ValidationInfo) -> str:
        known = (info.context or {}).get(context_key)
        if known is not None and value not in known:
            raise PydanticCustomError(
                f"unknown_{kind}",
                "unknown {kind} '{value}'; {hint}",
                {"kind": kind, "value": value, "hint": did_you_mean(value, known)},
            )
        return value

    return check


PointName = Annotated[str, AfterValidator(_check_name("point", "points"))]
"""A field naming a point of the sheet; checked against the task's sheet at validation."""

ColourName = Annotated[str, AfterValidator(_check_name("colour", "colours"))]
"""A field naming a marker colour; checked against the perception palette at validation."""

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
