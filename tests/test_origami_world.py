"""The origami table: registered, randomised by seed, and its camera locates the markers."""

import cv2
import numpy as np

from paperhand.perception.corners import CornerTracker
from paperhand.perception.fold_edge import PAPER_MIN_GREY
from paperhand.perception.fold_model import project
from paperhand.perception.surface import surface_heights
from paperhand.sheet import SheetSpec
from paperhand.world.catalog import worlds
from paperhand.world.origami import OrigamiParams, build
from paperhand.world.paper_sheet import marker_squares


def test_world_is_registered_for_the_dual_arm():
    spec = worlds()["origami-table"]
    assert spec.robot == "dual-arm" and spec.params is OrigamiParams


def test_camera_finds_every_marker_within_a_millimetre_and_a_half():
    sheet = SheetSpec.square()
    world = build(OrigamiParams(fold=("C", "A")), sheet, seed=3)
    try:
        assert abs(world.yaw) <= np.radians(5) and np.abs(world.offset).max() <= 0.010
        seen = CornerTracker(sheet.markers).update(world.robot.camera_frame("overhead"))
        c, s = np.cos(world.yaw), np.sin(world.yaw)
        rotation = np.array([[c, -s], [s, c]])
        for point, (x0, y0, x1, y1) in marker_squares(sheet).items():
            centre_sheet = np.array([(x0 + x1) / 2 - 75, (y0 + y1) / 2 - 75]) / 1000
            truth = world.offset + rotation @ centre_sheet
            error_mm = np.linalg.norm(seen[point].position[:2] - truth) * 1000
            assert error_mm < 1.5, (point, error_mm)
        metrics = world.metrics()
        assert metrics["fold"] == "C->A" and abs(metrics["corner_error_mm"] - 212.1) < 0.5
        assert metrics["creased_edges"] == 0 and not metrics["crease_formed"]
    finally:
        world.close()


def test_a_frame_is_the_same_whoever_else_looks():
    """Camera noise depends on (seed, camera, physics step) only: a frame a video or a trace
    renders in between leaves the frames the behaviours see unchanged."""
    params, sheet = OrigamiParams(fold=("C", "A")), SheetSpec.square()
    frames = []
    for extra_looks in (0, 3):
        world = build(params, sheet, seed=5)
        try:
            robot = world.robot
            for _ in range(extra_looks):
                robot.camera_frame("overhead")
            robot.advance()
            frames.append(robot.camera_frame("overhead"))
        finally:
            world.close()
    assert np.array_equal(frames[0].rgb, frames[1].rgb)
    assert np.array_equal(frames[0].depth, frames[1].depth)


def test_the_table_never_looks_like_paper():
    """Outside the sheet, the table reads darker than the grey at which the camera takes a pixel
    for paper (a specular highlight under the light once read as paper around the sheet)."""
    world = build(OrigamiParams(fold=("C", "A")), SheetSpec.square(), seed=3)
    try:
        frame = world.robot.camera_frame("overhead")
        grey = cv2.cvtColor(frame.rgb, cv2.COLOR_RGB2GRAY)
        corners = np.array([world.point_position(p) for p in "ABCD"])
        outline = np.round(project(frame.intrinsics, corners)).astype(np.int32)
        sheet = cv2.dilate(cv2.fillPoly(np.zeros(grey.shape, np.uint8), [outline], 1),
                           np.ones((7, 7), np.uint8))
        table = (sheet == 0) & (surface_heights(frame) < 0.002)
        assert table.sum() > grey.size / 2
        assert grey[table].max() < PAPER_MIN_GREY - 30
        assert np.median(grey[sheet > 0]) > PAPER_MIN_GREY + 30
    finally:
        world.close()
