"""Imports every module under ``primitives/`` and ``conditions/`` so that they register.

One behaviour per module, named after its YAML tag: adding a file is all it takes.
"""

import importlib
import pkgutil

from paperhand.behaviours import conditions, primitives

for _package in (primitives, conditions):
    for _module in pkgutil.iter_modules(_package.__path__):
        importlib.import_module(f"{_package.__name__}.{_module.name}")
