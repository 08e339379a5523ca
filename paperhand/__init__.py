"""paperhand: robot paper-handling tasks written as YAML task graphs of motion primitives."""

import os as _os

if "MUJOCO_GL" not in _os.environ and not _os.environ.get("DISPLAY"):
    # Offscreen rendering on headless machines goes through software EGL.
    _os.environ["MUJOCO_GL"] = "egl"

__version__ = "0.1.0"
