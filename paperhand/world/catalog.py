"""Imports every world module in this package so that each registers its :class:`WorldSpec`."""

import importlib
import pkgutil

import paperhand.world as _world
from paperhand.world.base import WORLDS, WorldSpec

_SKIP = {"base", "catalog"}


def worlds() -> dict[str, WorldSpec]:
    for module in pkgutil.iter_modules(_world.__path__):
        if module.name not in _SKIP and not module.name.startswith("_"):
            importlib.import_module(f"{_world.__name__}.{module.name}")
    return dict(sorted(WORLDS.items()))
