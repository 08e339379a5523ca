"""The names a task file may use, handed to the task language from outside.

``tasks/`` may not import ``world/`` (a behaviour must never see the simulator), so the worlds a
task may name arrive here as plain data; :func:`paperhand.catalog.default_catalog` builds the
full catalogue of the installed package.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

from paperhand.behaviours.registry import NodeSpec
from paperhand.params import Params


@dataclass(frozen=True)
class WorldInfo:
    robot: str
    params: type[Params]
    summary: str


@dataclass(frozen=True)
class Catalog:
    nodes: Mapping[str, NodeSpec]
    robots: Mapping[str, str]
    worlds: Mapping[str, WorldInfo] = field(default_factory=dict)
    colours: frozenset[str] = frozenset()
