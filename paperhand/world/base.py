"""The contract between a simulated world and the runner.

A world builds a MuJoCo scene for a task and a robot backend that implements
:class:`~paperhand.robots.interface.HandArm` over it. Ground truth leaves the world only
through :meth:`SimWorld.metrics` and :meth:`SimWorld.truth_check`, which the runner writes to
``result.json`` under ``truth`` and behaviours never see.
"""

from __future__ import annotations

import abc
from collections.abc import Callable, Collection
from dataclasses import dataclass
from typing import Any

from paperhand.params import Params, point_fields
from paperhand.robots.interface import HandArm
from paperhand.sheet import SheetSpec


class SimWorld(abc.ABC):
    """A running simulated world: a robot to drive and ground truth to evaluate."""

    @property
    @abc.abstractmethod
    def robot(self) -> HandArm: ...

    @abc.abstractmethod
    def metrics(self) -> dict[str, Any]:
        """Ground-truth measurements for evaluation (JSON-serialisable)."""

    def truth_check(self, condition: str, params: Params) -> bool | None:
        """Whether the task condition ``condition`` (its YAML name, e.g. ``coincide``) with
        ``params`` holds by ground truth now; ``None`` where the world has no ground-truth
        counterpart of that condition."""
        return None

    def close(self) -> None:
        """Release renderers and other resources."""
        return None


@dataclass(frozen=True)
class WorldSpec:
    """A world a task may name in ``world:``: its parameter model and how to build it.

    ``build(params, sheet, seed)`` returns a fresh :class:`SimWorld`. ``robot`` is the robot
    registry name the world provides.
    """

    name: str
    robot: str
    params: type[Params]
    summary: str
    build: Callable[[Any, SheetSpec, int], SimWorld]


class WorldParamError(ValueError):
    """World parameters that cannot work with this task (e.g. a point the sheet lacks)."""


def check_points(params: Params, points: Collection[str]) -> None:
    """Refuse world parameters that name points outside ``points``."""
    for field, names in point_fields(params):
        for name in names:
            if name not in points:
                raise WorldParamError(
                    f"world parameter {field!r} names point {name!r}, which the sheet does not "
                    f"have; name one of the sheet's points: {', '.join(sorted(points))}"
                )


WORLDS: dict[str, WorldSpec] = {}


def register_world(spec: WorldSpec) -> WorldSpec:
    WORLDS[spec.name] = spec
    return spec
