"""The run's corner tracker, shared by origami behaviours through ``context.memory``.

Key ``"corners"``: a :class:`~paperhand.perception.corners.CornerTracker`; every look renders
one frame of the overhead camera and updates it.
"""

from __future__ import annotations

from paperhand.behaviours.context import RunContext
from paperhand.perception.corners import CornerEstimate, CornerTracker

CAMERA = "overhead"


def tracker(context: RunContext) -> CornerTracker:
    found = context.memory.get("corners")
    if not isinstance(found, CornerTracker):
        found = CornerTracker(context.sheet.markers)
        context.memory["corners"] = found
    return found


def look(context: RunContext, camera: str = CAMERA) -> dict[str, CornerEstimate]:
    """Take one picture and return the estimate of every marked point seen so far."""
    return tracker(context).update(context.robot.camera_frame(camera))
