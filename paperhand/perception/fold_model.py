"""What the overhead camera should see of a sheet after a valley fold, and the fold that best
explains what it does see.

A fold is five numbers: where the fixed layer lies on the table (x, y, turn: the sheet frame's
pose) and where the crease actually runs (shifted along and turned about the ideal crease, the
perpendicular bisector of the moving point and its target). From these and the sheet spec the
model draws both layers: the fixed part of the sheet and of each marker, and over it the
moving part reflected about the crease, its markers seen from the back (markers show on both
faces). A marker the crease crosses therefore shows as the union of its two halves, which
depends on where the crease runs; fitting all of it at once is what keeps that from moving the
estimate of the hidden target with the flap.

Each marker colour and the sheet's outline are compared by their pixel counts and first
moments, over the pixels nothing hides (:class:`Evidence`); :func:`fit_fold` adjusts the five
numbers by damped Gauss-Newton from a start near the answer (the fixed layer where it was last
seen, or the last fit).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import cv2
import numpy as np

from paperhand.perception.colours import PALETTE
from paperhand.perception.corners import colour_mask, rotation_from_quaternion
from paperhand.perception.fold_edge import PAPER_MIN_GREY
from paperhand.perception.surface import surface_heights
from paperhand.robots.interface import CameraIntrinsics, Frame
from paperhand.sheet import MARKER_SIDE_MM, SheetSpec

OCCLUDER_M = 0.004
"""A pixel whose depth stands this much above the sheet and shows no marker colour is a finger
(or anything else over the sheet): it hides what is under it from the comparison."""
STEPS = np.array([0.0013, 0.0013, 0.008, 0.0013, 0.008])
"""Finite-difference steps of the five numbers: about a pixel at the sheet's corners."""
PAPER, NOTHING = 1, 0
SILHOUETTE = "sheet"
"""The comparison's name for the sheet's outline, both layers together."""
FINE = 4
TARGET_WEIGHT = 3.0
"""The target's residuals count this many times: what shows of it beside the flap is the most
direct evidence of the offset (on synthetic frames it brought 3 mm offsets that read 1.8-3.9
mm to 2.6-3.9 mm)."""
LAYER_M = 0.0002
"""How far the flap lies above the fixed layer where it lies on it."""
WINDOW_MARGIN_PX = 12
"""The comparison covers the sheet's silhouette and this many pixels around it."""


@dataclass(frozen=True)
class Fold:
    """``pose``: x, y (m) and turn (rad) of the sheet frame on the table; ``crease``: shift
    (m, toward the target) and turn (rad) of the actual crease from the ideal one."""

    pose: np.ndarray
    crease: np.ndarray

    @property
    def vector(self) -> np.ndarray:
        return np.r_[self.pose, self.crease]

    @classmethod
    def of(cls, vector: np.ndarray) -> Fold:
        return cls(np.asarray(vector[:3], float), np.asarray(vector[3:], float))

    def to_table(self, sheet_xy: np.ndarray) -> np.ndarray:
        x, y, turn = self.pose
        c, s = np.cos(turn), np.sin(turn)
        return np.asarray(sheet_xy, float) @ np.array([[c, s], [-s, c]]) + [x, y]


def _rotate(vector: np.ndarray, angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([c * vector[0] - s * vector[1], s * vector[0] + c * vector[1]])


def clip(polygon: np.ndarray, point: np.ndarray, normal: np.ndarray) -> np.ndarray:
    """The part of a convex polygon with ``(p - point) @ normal >= 0``."""
    out = []
    for a, b in zip(polygon, np.roll(polygon, -1, axis=0), strict=True):
        da, db = (a - point) @ normal, (b - point) @ normal
        if da >= 0:
            out.append(a)
        if da * db < 0:
            out.append(a + (b - a) * da / (da - db))
    return np.array(out, float).reshape(-1, 2)


def marker_square(sheet: SheetSpec, point: str) -> np.ndarray:
    """The point's marker square (4×2, m, sheet frame): centred on the point, shifted in to
    lie inside the sheet."""
    side = MARKER_SIDE_MM / 1000.0
    size = np.asarray(sheet.size_mm, float) / 1000.0
    centre = np.clip(sheet.point(point), side / 2, size - side / 2)
    return centre + side / 2 * np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]])


@dataclass(frozen=True)
class Crease:
    """A crease in the sheet frame: through ``point``, ``normal`` toward the fixed side."""

    point: np.ndarray
    normal: np.ndarray

    def reflect(self, xy: np.ndarray) -> np.ndarray:
        xy = np.asarray(xy, float)
        return xy - 2 * np.outer(np.atleast_2d(xy - self.point) @ self.normal,
                                 self.normal).reshape(xy.shape)


def crease_of(sheet: SheetSpec, moving: str, target: str, fold: Fold) -> Crease:
    a, b = sheet.point(target), sheet.point(moving)
    normal = (a - b) / np.linalg.norm(a - b)
    shift, turn = fold.crease
    return Crease((a + b) / 2 + normal * shift, _rotate(normal, turn))


@dataclass(frozen=True)
class Piece:
    """One convex piece the camera sees: table-plane polygon (m), colour (None: paper), and
    per vertex how far it is lifted with the flap (0 on the fixed layer and at the crease, 1
    as high as the moving point)."""

    polygon: np.ndarray
    colour: str | None
    on_flap: bool
    lift: np.ndarray


def pieces(sheet: SheetSpec, moving: str, target: str, fold: Fold) -> list[Piece]:
    """Both layers' pieces, bottom first: the fixed part, then the flap reflected over it."""
    crease = crease_of(sheet, moving, target, fold)
    w, h = np.asarray(sheet.size_mm, float) / 1000.0
    outline = np.array([[0, 0], [w, 0], [w, h], [0, h]], float)
    shapes: list[tuple[np.ndarray, str | None]] = [(outline, None)]
    shapes += [(marker_square(sheet, p), c) for p, c in sheet.markers.items()]
    reach = max(float((crease.point - sheet.point(moving)) @ crease.normal), 1e-6)
    out = []
    for on_flap in (False, True):
        for polygon, colour in shapes:
            part = clip(polygon, crease.point, -crease.normal if on_flap else crease.normal)
            if len(part) < 3:
                continue
            lift = np.zeros(len(part))
            if on_flap:
                lift = np.clip((crease.point - part) @ crease.normal / reach, 0.0, 1.0)
                part = crease.reflect(part)
            out.append(Piece(fold.to_table(part), colour, on_flap, lift))
    return out


def project(intr: CameraIntrinsics, points: np.ndarray) -> np.ndarray:
    """Base-frame points (k×3) -> pixel coordinates (k×2)."""
    rotation = rotation_from_quaternion(intr.pose.quaternion)
    local = (np.asarray(points, float) - intr.pose.position) @ rotation
    return np.stack([intr.fx * local[:, 0] / local[:, 2] + intr.cx,
                     intr.fy * local[:, 1] / local[:, 2] + intr.cy], axis=1)


def draw(intr: CameraIntrinsics, drawn: list[Piece], labels: Mapping[str, int],
         table_z: float, flap_z: float, window: tuple[int, int, int, int]) -> np.ndarray:
    """How much of each pixel of ``window`` (row, column, height, width) each label covers
    (labels × height × width): the pieces drawn bottom first on a grid :data:`FINE` times
    finer, so that the comparison changes smoothly as the fold does. The flap rises straight
    from the crease to ``flap_z`` at the moving point, :data:`LAYER_M` over the fixed layer."""
    row0, col0, height, width = window
    image = np.zeros((height * FINE, width * FINE), np.uint8)
    rise = max(flap_z - table_z - LAYER_M, 0.0)
    for piece in drawn:
        z = table_z + (LAYER_M if piece.on_flap else 0.0) + piece.lift * rise
        px = project(intr, np.c_[piece.polygon, z]) - (col0, row0)
        label = PAPER if piece.colour is None else labels[piece.colour]
        fine = ((px + 0.5) * FINE - 0.5) * 16
        cv2.fillPoly(image, [np.round(fine).astype(np.int32)], label, shift=4)
    return np.stack([cv2.resize((image == label).astype(np.float32), (width, height),
                                interpolation=cv2.INTER_AREA)
                     for label in range(max(labels.values()) + 1)])


@dataclass(frozen=True)
class Evidence:
    """What one frame shows: each colour's mask and the pixels hidden by something over the
    sheet (higher than :data:`OCCLUDER_M` above ``table_z``, of no marker colour)."""

    masks: dict[str, np.ndarray]
    sheet: np.ndarray
    """The sheet's silhouette: paper (bright) or marker colour."""
    hidden: np.ndarray
    z: np.ndarray
    """The height (m) of each pixel's surface."""
    table_z: float


def evidence(frame: Frame, colours: set[str], table_z: float) -> Evidence:
    if frame.depth is None:
        raise ValueError(f"camera {frame.camera!r} gives no depth image")
    hsv = cv2.cvtColor(frame.rgb, cv2.COLOR_RGB2HSV)
    masks = {c: colour_mask(hsv, PALETTE[c]) > 0 for c in sorted(colours)}
    sheet = cv2.cvtColor(frame.rgb, cv2.COLOR_RGB2GRAY) >= PAPER_MIN_GREY
    z = surface_heights(frame)
    hidden = z > table_z + OCCLUDER_M
    for mask in masks.values():
        hidden &= ~mask
        sheet |= mask
    return Evidence(masks, sheet, hidden, z, table_z)


@dataclass(frozen=True)
class Comparison:
    """Per colour: the pixels the fold predicts and those seen, both outside what is hidden;
    the fraction of its predicted pixels not hidden; and the mismatch (pixels): the count over
    a marker side, and the first moments over a marker's area (a centroid shift)."""

    predicted: dict[str, int]
    seen: dict[str, int]
    unhidden: dict[str, float]
    residuals: dict[str, np.ndarray]

    def worst(self) -> tuple[str, float]:
        colour = max(self.residuals, key=lambda c: float(np.abs(self.residuals[c]).max()))
        return colour, float(np.abs(self.residuals[colour]).max())


@dataclass(frozen=True)
class Problem:
    """A fold to fit: the sheet, which point moves onto which, and what a frame shows."""

    sheet: SheetSpec
    moving: str
    target: str
    intr: CameraIntrinsics
    seen: Evidence
    flap_z: float
    reference_px: np.ndarray
    """Each colour's moments are taken about this pixel (sorted colours × 2): where it shows,
    so that a count mismatch does not weigh as a shift."""
    window: tuple[int, int, int, int]
    """The part of the image compared (row, column, height, width): around the sheet."""

    def compare(self, fold: Fold) -> Comparison:
        colours = sorted(self.seen.masks)
        labels = {c: PAPER + 1 + i for i, c in enumerate(colours)}
        cover = draw(self.intr, pieces(self.sheet, self.moving, self.target, fold), labels,
                     self.seen.table_z, self.flap_z, self.window)
        row0, col0, height, width = self.window
        view = (slice(row0, row0 + height), slice(col0, col0 + width))
        shown_px = ~self.seen.hidden[view]
        distance = self.intr.pose.position[2] - self.seen.table_z
        side_px = MARKER_SIDE_MM / 1000.0 * self.intr.fx / distance
        rows, cols = np.indices((height, width))
        rows, cols = rows + row0, cols + col0
        predicted, shown, unhidden, residuals = {}, {}, {}, {}
        for (u0, v0), c in zip(self.reference_px, colours, strict=True):
            p = cover[labels[c]] * shown_px
            o = self.seen.masks[c][view] & shown_px
            predicted[c], shown[c] = round(float(p.sum())), int(o.sum())
            unhidden[c] = float(p.sum() / max(cover[labels[c]].sum(), 1e-9))
            du = float(((cols - u0) * p).sum() - (cols[o] - u0).sum())
            dv = float(((rows - v0) * p).sum() - (rows[o] - v0).sum())
            residuals[c] = np.array([(p.sum() - o.sum()) / side_px,
                                     du / side_px**2, dv / side_px**2])
        p = (1.0 - cover[NOTHING]) * shown_px
        o = self.seen.sheet[view] & shown_px
        scale = max(float(o.sum()), 1.0)
        u0, v0 = (cols[o].mean(), rows[o].mean()) if o.any() else (0.0, 0.0)
        du = float(((cols - u0) * p).sum() - (cols[o] - u0).sum()) / scale
        dv = float(((rows - v0) * p).sum() - (rows[o] - v0).sum()) / scale
        residuals[SILHOUETTE] = np.array([(p.sum() - o.sum()) / (4 * np.sqrt(scale)), du, dv])
        return Comparison(predicted, shown, unhidden, residuals)

    def residual(self, vector: np.ndarray) -> np.ndarray:
        """All residuals, the target's weighted :data:`TARGET_WEIGHT`: what shows of it is the
        most direct evidence of the offset."""
        target = self.sheet.markers.get(self.target)
        found = self.compare(Fold.of(vector)).residuals
        return np.concatenate([r * (TARGET_WEIGHT if c == target else 1.0)
                               for c, r in found.items()])


def problem(sheet: SheetSpec, moving: str, target: str, frame: Frame, table_z: float,
            flap_z: float) -> Problem:
    seen = evidence(frame, set(sheet.markers.values()), table_z)
    reference = []
    for colour in sorted(seen.masks):
        rows, cols = np.nonzero(seen.masks[colour] & ~seen.hidden)
        centre = (frame.intrinsics.cx, frame.intrinsics.cy)
        reference.append((cols.mean(), rows.mean()) if len(rows) else centre)
    rows, cols = np.nonzero(seen.sheet)
    if len(rows) == 0:
        rows, cols = np.array([0, frame.intrinsics.height - 1]), np.array([0, frame.intrinsics.width - 1])
    margin = WINDOW_MARGIN_PX
    top, left = max(int(rows.min()) - margin, 0), max(int(cols.min()) - margin, 0)
    bottom = min(int(rows.max()) + margin + 1, frame.intrinsics.height)
    right = min(int(cols.max()) + margin + 1, frame.intrinsics.width)
    return Problem(sheet, moving, target, frame.intrinsics, seen, flap_z, np.array(reference),
                   (top, left, bottom - top, right - left))


def fit_fold(task: Problem, start: Fold, iterations: int = 15) -> tuple[Fold, Comparison]:
    """The fold whose drawing best matches the frame, by damped Gauss-Newton from ``start``."""
    x = start.vector.copy()
    r = task.residual(x)
    damping = 1e-2
    for _ in range(iterations):
        jacobian = np.stack([(task.residual(x + step) - r) / step[i]
                             for i, step in enumerate(np.diag(STEPS))], axis=1)
        normal = jacobian.T @ jacobian
        lhs = normal + damping * np.diag(np.diag(normal)) + 1e-9 * np.eye(len(x))
        dx = np.linalg.solve(lhs, -jacobian.T @ r)
        trial = task.residual(x + dx)
        if trial @ trial < r @ r:
            x, r = x + dx, trial
            damping = max(damping / 3, 1e-4)
            if np.all(np.abs(dx) < STEPS / 20):
                break
        else:
            damping *= 4
            if damping > 10.0:
                break
    fold = Fold.of(x)
    return fold, task.compare(fold)


ON_CREASE_M = 0.001
"""A marked point this close to the crease lies on it, and counts as fixed."""


def fixed_layer(sheet: SheetSpec, moving: str, target: str) -> list[str]:
    """The marked points that stay with ``target`` when a valley fold brings ``moving`` onto
    it: those on its side of the ideal crease or on it."""
    crease = crease_of(sheet, moving, target, Fold(np.zeros(3), np.zeros(2)))
    return sorted(p for p in sheet.markers if p not in (moving, target)
                  and (sheet.point(p) - crease.point) @ crease.normal >= -ON_CREASE_M)


def pose_from(sheet: SheetSpec, positions: Mapping[str, np.ndarray]) -> np.ndarray:
    """x, y, turn of the sheet frame on the table that best puts the marker centres of the
    given points (two or more) at their positions (least squares, no mirror)."""
    names = sorted(positions)
    p = np.array([marker_square(sheet, n).mean(axis=0) for n in names])
    q = np.array([np.asarray(positions[n], float)[:2] for n in names])
    pc, qc = p.mean(axis=0), q.mean(axis=0)
    cross = (p - pc).T @ (q - qc)
    turn = float(np.arctan2(cross[0, 1] - cross[1, 0], cross[0, 0] + cross[1, 1]))
    shift = qc - _rotate(pc, turn)
    return np.array([shift[0], shift[1], turn])
