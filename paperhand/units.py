"""The unit a parameter's key ends with (``stroke_mm`` is in mm, ``speed_deg_s`` in deg/s)."""

from __future__ import annotations

from typing import Any

_SUFFIXES = (("_mm_s", "mm/s"), ("_rad_s", "rad/s"), ("_deg_s", "deg/s"), ("_m_s", "m/s"),
             ("_mm", "mm"), ("_s", "s"), ("_n", "N"), ("_rad", "rad"), ("_hz", "Hz"),
             ("_deg", "deg"), ("_m", "m"), ("_g", "g"), ("_px", "px"))


def unit_of(name: str, extra: Any = None) -> str:
    """The unit of the parameter ``name`` (``extra``: its ``json_schema_extra``), or ""."""
    if isinstance(extra, dict) and "unit" in extra:
        return str(extra["unit"])
    return next((unit for suffix, unit in _SUFFIXES if name.endswith(suffix)), "")
