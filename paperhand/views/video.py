"""A video of a run from one camera, at a frame rate of robot time, captioned with the
running primitive and the time."""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any

import cv2
import numpy as np
import py_trees

from paperhand.behaviours.context import RunContext
from paperhand.views.active import active_primitives


def caption(rgb: np.ndarray, lines: list[str]) -> np.ndarray:
    """The frame as BGR with text lines drawn on a dark band at the top."""
    bgr = cv2.cvtColor(np.ascontiguousarray(rgb), cv2.COLOR_RGB2BGR)
    scale = max(0.35, bgr.shape[1] / 900)
    step = int(22 * scale) + 4
    cv2.rectangle(bgr, (0, 0), (bgr.shape[1], step * len(lines) + 4), (20, 20, 20), -1)
    for index, line in enumerate(lines):
        origin = (4, step * (index + 1) - 2)
        cv2.putText(bgr, line, origin, cv2.FONT_HERSHEY_SIMPLEX, scale, (255, 255, 255), 1,
                    cv2.LINE_AA)
    return bgr


class VideoWriter:
    """Run observer writing an mp4 (MPEG-4 Part 2, ``mp4v``) of ``camera`` at ``fps``.

    One frame is rendered every ``1 / fps`` seconds of robot time, so the video plays at
    real speed whatever the tick rate. ``camera=None`` takes the robot's first camera.
    """

    def __init__(self, path: str | os.PathLike[str], camera: str | None = None,
                 fps: float = 25.0) -> None:
        self.path = Path(path)
        self.camera = camera
        self.fps = fps
        self.frames_written = 0
        self._writer: cv2.VideoWriter | None = None

    def started(self, tree: py_trees.trees.BehaviourTree, context: RunContext, task: str) -> None:
        cameras = list(context.robot.describe().get("cameras", ()))
        if self.camera is None:
            if not cameras:
                raise ValueError(f"robot {context.robot.name!r} has no camera to film with")
            self.camera = cameras[0]
        elif self.camera not in cameras:
            raise ValueError(f"no camera {self.camera!r} on {context.robot.name!r}; "
                             f"cameras: {', '.join(cameras) or 'none'}")
        self._task = task
        self._next_index = 0
        self.path.parent.mkdir(parents=True, exist_ok=True)

    def ticked(self, tree: py_trees.trees.BehaviourTree, context: RunContext) -> None:
        time_s = context.robot.time_s
        if time_s * self.fps < self._next_index - 1e-9:
            return
        frame = context.robot.camera_frame(self.camera or "")
        lines = [f"{self._task}  t={time_s:6.2f} s", active_primitives(tree) or "-"]
        image = caption(frame.rgb, lines)
        if self._writer is None:
            height, width = image.shape[:2]
            fourcc = cv2.VideoWriter_fourcc(*"mp4v")
            self._writer = cv2.VideoWriter(str(self.path), fourcc, self.fps, (width, height))
            if not self._writer.isOpened():
                raise RuntimeError(f"OpenCV cannot write mp4v video to {self.path}")
        due = math.floor(time_s * self.fps + 1e-9) + 1
        for _ in range(due - self._next_index):
            self._writer.write(image)
            self.frames_written += 1
        self._next_index = due

    def finished(self, result: dict[str, Any]) -> None:
        if self._writer is not None:
            self._writer.release()
            self._writer = None
