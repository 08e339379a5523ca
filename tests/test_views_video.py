"""The video observer writes an mp4 at a frame rate of robot time, captioned."""

from __future__ import annotations

import cv2
import pytest
from _trace_double import ScriptedHand, run, sample_tree

from paperhand.tasks.observer import ObserverRefused
from paperhand.views.video import VideoWriter


def test_video_has_one_frame_per_period_of_robot_time(tmp_path):
    robot = ScriptedHand(image_size=(160, 120))
    video = VideoWriter(tmp_path / "out.mp4", "top", fps=25)
    run(sample_tree(), robot, [video])
    capture = cv2.VideoCapture(str(tmp_path / "out.mp4"))
    frames = []
    while True:
        ok, image = capture.read()
        if not ok:
            break
        frames.append(image)
    assert len(frames) == video.frames_written == int(robot.time_s * 25) + 1
    assert frames[0].shape == (46 + 360, 480, 3)
    assert capture.get(cv2.CAP_PROP_FPS) == pytest.approx(25)
    caption_band = frames[0][:46]
    assert caption_band.mean() < 40 and caption_band.max() > 200


def test_unknown_camera_is_refused(tmp_path):
    with pytest.raises(ObserverRefused, match="no camera 'side'"):
        run(sample_tree(), ScriptedHand(), [VideoWriter(tmp_path / "x.mp4", "side")])
