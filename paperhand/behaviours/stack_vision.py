"""The stack camera as the separation conditions see it: one count per image, cached.

Conditions call :func:`strips_past`; the frame is taken (rendered) only then, at most once per
robot time and camera, and its counts are shared through ``context.memory["stack_vision"]``;
each frame taken adds one to ``context.signals["vision_frames"]``.
"""

from __future__ import annotations

from pydantic import Field

from paperhand.behaviours.context import RunContext
from paperhand.params import Params
from paperhand.perception import marker_count

MEMORY_KEY = "stack_vision"
FRAMES_SIGNAL = "vision_frames"
"""Frames the conditions took (observers' frames are not counted; the world's
``camera_frames_rendered`` counts every frame rendered)."""


class StackCamera(Params):
    """Which camera sees the stack and how it is calibrated (the rig's documented defaults)."""

    camera: str = "stack"
    camera_distance_mm: float = Field(80.0, gt=0.0, description="camera to the sheets' face")
    axis_x_mm: float = Field(45.0, description="where the optical axis meets x (rest rear edge 0)")
    feed_to_image_left: bool = Field(True, description="sheets move toward the image's left")
    strip_width_mm: float = Field(1.0, gt=0.0, description="marker one sheet shows (stagger)")
    dark_level: int = Field(60, ge=1, le=254, description="grey level below which is marker")


def strips_past(context: RunContext, camera: StackCamera, x_mm: float) -> float:
    """Marker strips past ``x_mm`` in the camera's latest image (taken now if not yet)."""
    memory = context.memory.setdefault(MEMORY_KEY, {})
    now = context.robot.time_s
    cached = memory.get(camera.camera)
    if cached is None or cached[0] != now:
        frame = context.robot.camera_frame(camera.camera)
        context.signal(FRAMES_SIGNAL, context.signals.get(FRAMES_SIGNAL, 0.0) + 1)
        calibration = marker_count.calibration_from_pinhole(
            frame.intrinsics.fx,
            frame.intrinsics.cx,
            camera.camera_distance_mm,
            camera.axis_x_mm,
            camera.strip_width_mm,
            -1 if camera.feed_to_image_left else 1,
            camera.dark_level,
        )
        cached = (now, frame.rgb, calibration, {})
        memory[camera.camera] = cached
    _, rgb, calibration, counts = cached
    if x_mm not in counts:
        counts[x_mm] = marker_count.strips_past(rgb, calibration, x_mm)
    return counts[x_mm]
