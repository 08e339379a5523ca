"""The catalogue of the installed package: primitives, conditions, robots, worlds, colours."""

from __future__ import annotations

from functools import cache

from paperhand.behaviours.registry import specs
from paperhand.perception.colours import known_colours
from paperhand.robots.registry import ROBOTS
from paperhand.tasks.catalog import Catalog, WorldInfo
from paperhand.world.catalog import worlds


@cache
def default_catalog() -> Catalog:
    return Catalog(
        nodes=specs(),
        robots=dict(ROBOTS),
        worlds={n: WorldInfo(w.robot, w.params, w.summary) for n, w in worlds().items()},
        colours=frozenset(known_colours()),
    )
