"""A sheet mesh whose rows of edges run straight along one line, from outline to outline.

MuJoCo's flex triangles stay flat, so a sheet bends tight only along mesh edges. A loop of
paper pressed flat becomes a tube whose two bends roll across the sheet until they meet at
the crease, so pressing a fold flat needs straight lines of edges parallel to the crease all
the way across the sheet, not one line on it (``bench/fold_flatness.py``: 0.8 mm flat on such
rows, 14 mm on a lattice no fold was chosen for, 9 mm with the rows 2° off the crease). This
is the mesh the world refines the sheet to where the paper is first pressed while sharply
bent (:mod:`paperhand.world.remesh`), so that the crease is wherever the paper bent, as
adaptive cloth and paper simulators refine where a sheet bends (Narain, Pfaff and O'Brien,
"Folding and crumpling adaptive sheets", SIGGRAPH 2013).

Rows lie ``spacing × √3/2`` apart, one through ``through``; vertices along each row are
``spacing`` apart, every other row shifted by half, so triangles are near-equilateral.
Between two rows the sheet is a convex strip, zipped into triangles along the rows, so every
row segment is a chain of mesh edges. The sheet's corners
are vertices; a row that passes within ``SNAP`` spacings of a corner ends on it.
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from paperhand.world.sheet_mesh import ROW_RATIO, SheetMesh

SNAP = 0.3
"""A row's end this many spacings from a corner moves onto the corner."""


def rows_along(
    size_m: tuple[float, float], spacing_m: float, through: np.ndarray, along: np.ndarray
) -> SheetMesh:
    """The mesh of a ``size_m`` rectangle with rows of edges along ``along`` (a 2D direction,
    sheet frame), one of them through the point ``through`` (m)."""
    w, h = size_m
    d = np.asarray(along, float) / np.linalg.norm(along)
    n = np.array([-d[1], d[0]])
    p0 = np.asarray(through, float)
    corners = np.array([(0.0, 0.0), (w, 0.0), (w, h), (0.0, h)])
    height = spacing_m * ROW_RATIO
    level = (corners - p0) @ n
    first = math.ceil((level.min() + 0.5 * height) / height)
    last = math.floor((level.max() - 0.5 * height) / height)
    levels = [-np.inf, *(k * height for k in range(first, last + 1)), np.inf]
    shifts = {k * height: 0.5 * (k % 2) for k in range(first, last + 1)}
    vertices: dict[tuple[int, int], int] = {}
    points: list[np.ndarray] = []

    def index(p: np.ndarray) -> int:
        key = (round(p[0] / spacing_m * 1e6), round(p[1] / spacing_m * 1e6))
        if key not in vertices:
            vertices[key] = len(points)
            points.append(p)
        return vertices[key]

    triangles: list[tuple[int, int, int]] = []
    for lo, hi in itertools.pairwise(levels):
        ring = _clip(_clip(corners, p0, n, lo, keep_above=True), p0, n, hi, keep_above=False)
        boundary: list[np.ndarray] = []
        for a, b in zip(ring, ring[1:] + ring[:1], strict=True):
            snapped = _snap(a, corners, spacing_m), _snap(b, corners, spacing_m)
            boundary.append(snapped[0])
            on_row = [v for v in (lo, hi) if np.isfinite(v)
                      and abs(_level(a, p0, n) - v) < 1e-9 and abs(_level(b, p0, n) - v) < 1e-9]
            if on_row:
                boundary += _row_points(a, b, p0, d, n, on_row[0], shifts[on_row[0]], spacing_m)
            else:
                boundary += _outline_points(*snapped, spacing_m)
        ids = [index(p) for p in boundary]
        ids = [v for i, v in enumerate(ids) if v != ids[i - 1]]
        triangles += _zip(np.array(points), ids, d)
    flat = np.array(points)
    return SheetMesh(np.c_[flat, np.zeros(len(flat))], np.array(triangles, dtype=int))


def _level(p: np.ndarray, p0: np.ndarray, n: np.ndarray) -> float:
    return float((p - p0) @ n)


def _clip(
    ring: np.ndarray | list[np.ndarray], p0: np.ndarray, n: np.ndarray, level: float,
    keep_above: bool,
) -> list[np.ndarray]:
    """The convex polygon ``ring`` cut by the line at ``level`` (Sutherland-Hodgman), keeping
    the side above or below it; the cut's ends lie exactly on the line."""
    if not np.isfinite(level):
        return [np.asarray(p, float) for p in ring]
    sign = 1.0 if keep_above else -1.0
    out: list[np.ndarray] = []
    ring = [np.asarray(p, float) for p in ring]
    for a, b in zip(ring, ring[1:] + ring[:1], strict=True):
        sa, sb = sign * (_level(a, p0, n) - level), sign * (_level(b, p0, n) - level)
        if sa >= 0:
            out.append(a)
        if (sa > 0 > sb) or (sa < 0 < sb):
            t = sa / (sa - sb)
            cut = a + (b - a) * t
            out.append(cut - n * (_level(cut, p0, n) - level))
    return out


def _snap(p: np.ndarray, corners: np.ndarray, spacing: float) -> np.ndarray:
    near = np.linalg.norm(corners - p, axis=1)
    return corners[int(np.argmin(near))] if near.min() < SNAP * spacing else p


def _row_points(
    a: np.ndarray, b: np.ndarray, p0: np.ndarray, d: np.ndarray, n: np.ndarray, level: float,
    shift: float, spacing: float,
) -> list[np.ndarray]:
    """The row's vertices strictly between its ends ``a`` and ``b``, in order from ``a``."""
    ta, tb = float((a - p0) @ d), float((b - p0) @ d)
    lo, hi = min(ta, tb), max(ta, tb)
    margin = spacing / 2
    steps = range(math.floor(lo / spacing) - 1, math.ceil(hi / spacing) + 2)
    ts = [(k + shift) * spacing for k in steps]
    ts = sorted((t for t in ts if lo + margin < t < hi - margin), reverse=ta > tb)
    return [p0 + n * level + d * t for t in ts]


def _outline_points(a: np.ndarray, b: np.ndarray, spacing: float) -> list[np.ndarray]:
    """Points evenly about ``spacing`` apart strictly between ``a`` and ``b``."""
    count = round(float(np.linalg.norm(b - a)) / spacing)
    return [a + (b - a) * k / count for k in range(1, count)]


def _zip(points: np.ndarray, ring: list[int], d: np.ndarray) -> list[tuple[int, int, int]]:
    """Triangles of the convex counter-clockwise polygon ``ring``: split at its first and last
    vertex along ``d`` into a lower and an upper chain, zipped by advancing along whichever
    chain's next vertex comes first along ``d``."""
    along = points[ring] @ d
    first, last = int(np.argmin(along)), int(np.argmax(along))
    turn = ring[first:] + ring[:first]
    split = (last - first) % len(ring)
    lower = turn[: split + 1]
    upper = [turn[0], *turn[split:][::-1]]
    i = j = 0
    triangles = []
    while i < len(lower) - 1 or j < len(upper) - 1:
        on_lower = (lower[i], lower[i + 1], upper[j]) if i < len(lower) - 1 else None
        on_upper = (lower[i], upper[j + 1], upper[j]) if j < len(upper) - 1 else None
        lower_first = on_upper is None or (
            on_lower is not None and points[lower[i + 1]] @ d <= points[upper[j + 1]] @ d
        )
        if lower_first and on_upper is not None and _flat(points, on_lower):
            lower_first = False
        elif not lower_first and on_lower is not None and _flat(points, on_upper):
            lower_first = True
        triangle = on_lower if lower_first else on_upper
        i, j = (i + 1, j) if lower_first else (i, j + 1)
        if len(set(triangle)) == 3:
            triangles.append(triangle)
    return triangles


def _flat(points: np.ndarray, triangle: tuple[int, int, int]) -> bool:
    """Whether three vertices lie on one line (a repeated vertex is no triangle at all)."""
    if len(set(triangle)) < 3:
        return False
    a, b, c = points[list(triangle)]
    ab, ac = b - a, c - a
    return abs(ab[0] * ac[1] - ab[1] * ac[0]) < 1e-12 * max(ab @ ab, ac @ ac)
