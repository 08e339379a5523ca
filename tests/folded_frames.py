"""Synthetic overhead RGB-D frames of the 15 cm origami sheet, flat or folded C onto A, with
fingers over it: what the judge's tests show the camera.

The camera looks straight down from 0.5 m (1.25 mm pixels, about the simulated camera's 1.33).
Shapes are polygons at a height, drawn bottom to top with sub-pixel edges; the depth image
holds the top one's depth. The sheet lies with A at ``origin_mm`` (the table's (0, 0) is the
image centre), turned ``angle_deg``; folded, the part on C's side of a crease is reflected
over the rest, as paper folds: the flap stays joined to the fixed part along the crease.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import cv2
import numpy as np
from doubles import ScriptedHandArm

from paperhand.palette import RGB
from paperhand.perception.fold_model import clip
from paperhand.robots.interface import CameraIntrinsics, Frame, Pose
from paperhand.sheet import MARKER_SIDE_MM, SheetSpec

DOWN = np.array([0.0, 1.0, 0.0, 0.0])
CAMERA_Z_M = 0.5
FOCAL_PX = 400.0
WIDTH, HEIGHT = 320, 240
M_PER_PX = CAMERA_Z_M / FOCAL_PX
PAPER = (235, 235, 235)
TABLE = (60, 60, 60)
FINGER = (150, 150, 150)
LAYER_MM = 0.2
SHIFT_BITS = 8
SUPERSAMPLE = 8
SHEET = SheetSpec.square()


@dataclass
class Shape:
    polygon_m: np.ndarray
    height_m: np.ndarray
    """Per vertex: a shape may slope, as a flap rising from its crease does."""
    rgb: tuple[int, ...]


@dataclass
class Scene:
    shapes: list[Shape] = field(default_factory=list)

    def add(self, polygon_m: np.ndarray, height_m: float | np.ndarray,
            rgb: tuple[int, ...]) -> Scene:
        if len(polygon_m) >= 3:
            heights = np.broadcast_to(np.asarray(height_m, float), (len(polygon_m),)).copy()
            self.shapes.append(Shape(np.asarray(polygon_m, float), heights, rgb))
        return self

    def finger(self, centre_mm: tuple[float, float], size_mm: tuple[float, float],
               height_mm: float = 10.0) -> Scene:
        """A grey fingertip: an axis-aligned rectangle over the table point ``centre_mm``."""
        (x, y), (w, h) = centre_mm, size_mm
        box = np.array([[x - w / 2, y - h / 2], [x + w / 2, y - h / 2],
                        [x + w / 2, y + h / 2], [x - w / 2, y + h / 2]]) / 1000.0
        return self.add(box, height_mm / 1000.0, FINGER)

    def frame(self, time_s: float = 0.0) -> Frame:
        """Rendered at ``SUPERSAMPLE`` times the resolution and averaged, so that edge pixels
        mix their colours and depths as a camera's do."""
        k = SUPERSAMPLE
        rgb = np.zeros((HEIGHT * k, WIDTH * k, 3), np.uint8)
        rgb[:] = TABLE
        depth = np.full((HEIGHT * k, WIDTH * k), CAMERA_Z_M, np.float32)
        for shape in self.shapes:
            distance = CAMERA_Z_M - shape.height_m
            u = (WIDTH / 2 + FOCAL_PX * shape.polygon_m[:, 0] / distance) * k - 0.5
            v = (HEIGHT / 2 - FOCAL_PX * shape.polygon_m[:, 1] / distance) * k - 0.5
            pts = np.round(np.stack([u, v], axis=1) * (1 << SHIFT_BITS)).astype(np.int32)
            cv2.fillPoly(rgb, [pts], shape.rgb, lineType=cv2.LINE_8, shift=SHIFT_BITS)
            if np.ptp(shape.height_m) < 1e-9:
                cv2.fillPoly(depth, [pts], float(distance[0]), lineType=cv2.LINE_8,
                             shift=SHIFT_BITS)
                continue
            # A sloping shape: the depth of the plane through its vertices, pixel by pixel.
            plane, *_ = np.linalg.lstsq(np.c_[u, v, np.ones_like(u)], distance, rcond=None)
            inside = np.zeros(depth.shape, np.uint8)
            cv2.fillPoly(inside, [pts], 1, lineType=cv2.LINE_8, shift=SHIFT_BITS)
            rows, cols = np.nonzero(inside)
            depth[rows, cols] = cols * plane[0] + rows * plane[1] + plane[2]
        rgb = cv2.resize(rgb, (WIDTH, HEIGHT), interpolation=cv2.INTER_AREA)
        depth = cv2.resize(depth, (WIDTH, HEIGHT), interpolation=cv2.INTER_AREA)
        intr = CameraIntrinsics(WIDTH, HEIGHT, FOCAL_PX, FOCAL_PX, WIDTH / 2 - 0.5,
                                HEIGHT / 2 - 0.5, Pose(np.array([0.0, 0.0, CAMERA_Z_M]), DOWN))
        return Frame("overhead", time_s, rgb, intr, depth)


def _square(x0: float, y0: float, side: float) -> np.ndarray:
    return np.array([[x0, y0], [x0 + side, y0], [x0 + side, y0 + side], [x0, y0 + side]])


def _marker_squares(sheet: SheetSpec) -> dict[str, np.ndarray]:
    w, h = sheet.size_mm
    side = MARKER_SIDE_MM
    out = {}
    for point in sheet.markers:
        x, y = sheet.points[point]
        out[point] = _square(min(max(x - side / 2, 0.0), w - side),
                             min(max(y - side / 2, 0.0), h - side), side)
    return out


@dataclass(frozen=True)
class Placement:
    """Where the sheet's fixed layer lies on the table: A at ``origin_mm``, turned."""

    origin_mm: tuple[float, float] = (-75.0, -75.0)
    angle_deg: float = 0.0

    def rotation(self) -> np.ndarray:
        a = np.radians(self.angle_deg)
        return np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])

    def __call__(self, sheet_mm: np.ndarray) -> np.ndarray:
        return (np.asarray(sheet_mm) @ self.rotation().T + self.origin_mm) / 1000.0

    def point_mm(self, name: str, sheet: SheetSpec = SHEET) -> np.ndarray:
        """A marker's centre on the table (mm)."""
        return self(_marker_squares(sheet)[name].mean(axis=0)) * 1000.0


def flat(place: Placement = Placement(), scene: Scene | None = None,
         hide: tuple[str, ...] = ()) -> Scene:
    """The whole sheet lying flat, its markers showing except those in ``hide``."""
    scene = scene or Scene()
    w, h = SHEET.size_mm
    scene.add(place(_square(0, 0, w) * [1, h / w]), 0.0, PAPER)
    for point, square in _marker_squares(SHEET).items():
        if point not in hide:
            scene.add(place(square), 0.0, marker_rgb(point))
    return scene


def folded(place: Placement = Placement(), off_mm: tuple[float, float] = (0.0, 0.0),
           flap_up_mm: float = 0.0, flap: bool = True, loop_mm: float = 0.0,
           scene: Scene | None = None) -> Scene:
    """The sheet folded so that C lands ``off_mm`` (table frame) from A: along the
    perpendicular bisector of C and that spot, the part on C's side reflected over the rest,
    its corner C lifted ``flap_up_mm`` (the flap rising straight from the crease; without
    ``flap``: standing straight up over the crease, out of the camera's sight). With
    ``loop_mm`` the fold is not yet pressed: the paper curls over in a half circle of that
    radius, which bulges past the fixed part's edge by the radius and lifts the flap by twice
    it; the flap lands where a sharp fold along the bisector puts it, the fixed part ends π/2
    radii short of the bisector."""
    scene = scene or Scene()
    w, _ = SHEET.size_mm
    sheet = _square(0, 0, w)
    c = np.array(SHEET.points["C"])
    a = np.array(SHEET.points["A"]) + np.asarray(off_mm) @ place.rotation()
    mid, normal = (a + c) / 2, (a - c) / np.linalg.norm(a - c)
    along = np.array([-normal[1], normal[0]])
    edge = mid + normal * np.pi * loop_mm / 2  # where the fixed part ends
    squares = _marker_squares(SHEET)
    shapes = [(None, sheet), *squares.items()]
    for point, square in shapes:
        scene.add(place(clip(square, edge, normal)), 0.0,
                  PAPER if point is None else marker_rgb(point))
    if not flap:
        return scene
    arc = np.pi * loop_mm
    for point, square in shapes if loop_mm > 0 else []:
        # The loop's upper half, seen from above: paper from π/2 to π radii round the curl.
        top = clip(clip(square, edge - normal * arc / 2, -normal), edge - normal * arc, normal)
        if len(top) < 3:
            continue
        d = (edge - top) @ normal
        out = loop_mm * (1 - (d - arc / 2) / (arc / 2))
        seen = edge + np.outer((top - edge) @ along, along) - np.outer(out, normal)
        scene.add(place(seen), (LAYER_MM + loop_mm * (1 + (d - arc / 2) / (arc / 2))) / 1000.0,
                  PAPER if point is None else marker_rgb(point))

    def moved(polygon: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The reflected part, and its height: rising from the crease to C's lift."""
        half = clip(polygon, edge - normal * arc, -normal)
        away = (mid - half) @ normal / ((mid - c) @ normal)
        return place(half - 2 * np.outer((half - mid) @ normal, normal)), away

    for point, square in shapes:
        polygon, away = moved(square)
        heights = (LAYER_MM + 2 * loop_mm + flap_up_mm * away) / 1000.0
        scene.add(polygon, heights, PAPER if point is None else marker_rgb(point))
    return scene


def marker_rgb(point: str) -> tuple[int, ...]:
    return tuple(round(c * 255) for c in RGB[SHEET.markers[point]])


class FrameCamera(ScriptedHandArm):
    """A dual-arm stand-in whose camera shows prepared frames, one per look."""

    def __init__(self, frames: list[Frame]) -> None:
        super().__init__()
        self.frames = frames

    @property
    def name(self) -> str:
        return "dual-arm"

    def camera_frame(self, camera: str) -> Frame:
        return self.frames.pop(0)
