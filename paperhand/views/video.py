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
from paperhand.robots.interface import RobotError
from paperhand.tasks.observer import ObserverRefused
from paperhand.views.active import active_primitives

MIN_WIDTH = 480
LINE_HEIGHT = 20


def caption(rgb: np.ndarray, lines: list[str]) -> np.ndarray:
    """The frame as BGR under a dark band holding the text lines.

    Frames narrower than ``MIN_WIDTH`` are enlarged by a whole factor so the text fits.
    """
    bgr = cv2.cvtColor(np.ascontiguousarray(rgb), cv2.COLOR_RGB2BGR)
    factor = max(1, math.ceil(MIN_WIDTH / bgr.shape[1]))
    if factor > 1:
        bgr = cv2.resize(bgr, None, fx=factor, fy=factor, interpolation=cv2.INTER_NEAREST)
    band = np.full((LINE_HEIGHT * len(lines) + 6, bgr.shape[1], 3), 20, dtype=np.uint8)
    for index, line in enumerate(lines):
        origin = (6, LINE_HEIGHT * (index + 1) - 2)
        cv2.putText(band, line, origin, cv2.FONT_HERSHEY_SIMPLEX, 0.5, (255, 255, 255), 1,
                    cv2.LINE_AA)
    return np.vstack([band, bgr])


class VideoWriter:
    """Run observer writing an mp4 (MPEG-4 Part 2, ``mp4v``) of ``camera`` at ``fps``.

    One frame is rendered every ``1 / fps`` seconds of robot time, so the video plays at
    real speed whatever the tick rate. ``camera=None`` takes the robot's first camera; an
    unknown camera raises :class:`ObserverRefused` in ``started`` (the run is INVALID, exit 2).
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
                raise RobotError(f"robot {context.robot.name!r} has no camera to film with")
            self.camera = cameras[0]
        elif self.camera not in cameras:
            raise ObserverRefused(f"no camera {self.camera!r} on {context.robot.name!r}; "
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
