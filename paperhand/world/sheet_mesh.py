"""The sheet's triangle mesh: a near-equilateral lattice that no fold was chosen for.

Rows of vertices run along the sheet's x edge, every other row shifted by half a spacing, with
the sheet's two x = const edges closing each row. Mesh edges therefore run at 0° and about ±60°
to the x edge only: neither diagonal, neither midline (the row count is odd, so no row lies on
the y midline) and no other line a fold would use lies on mesh edges. A crease forms on the
edges nearest wherever the paper is pressed after it bends, a zigzag within half a row of the
line, as it must on any mesh that was not built for the fold.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

ROW_RATIO = np.sqrt(3.0) / 2.0
"""Row height over vertex spacing in an equilateral lattice."""


@dataclass(frozen=True)
class SheetMesh:
    """Vertices (N×3, sheet frame, metres, z = 0) and counter-clockwise triangles (M×3)."""

    points: np.ndarray
    triangles: np.ndarray

    def locate(self, xy_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The triangle containing a point of the flat sheet: its vertex indices and the
        point's barycentric weights, so the point can be followed as the sheet moves."""
        p = np.asarray(xy_m, dtype=float)
        a, b, c = (self.points[self.triangles[:, k], :2] for k in range(3))
        v0, v1, v2 = b - a, c - a, p - a
        d00 = np.sum(v0 * v0, 1)
        d01 = np.sum(v0 * v1, 1)
        d11 = np.sum(v1 * v1, 1)
        d20 = np.sum(v2 * v0, 1)
        d21 = np.sum(v2 * v1, 1)
        denom = d00 * d11 - d01 * d01
        v = (d11 * d20 - d01 * d21) / denom
        w = (d00 * d21 - d01 * d20) / denom
        weights = np.column_stack([1.0 - v - w, v, w])
        best = int(np.argmax(weights.min(axis=1)))
        return self.triangles[best].copy(), np.clip(weights[best], 0.0, 1.0)


def lattice(size_m: tuple[float, float], spacing_m: float) -> SheetMesh:
    """A near-equilateral mesh of a ``size_m`` rectangle with vertices about ``spacing_m``
    apart; the four corners are vertices."""
    w, h = size_m
    columns = max(2, round(w / spacing_m))
    rows = max(3, round(h / (spacing_m * ROW_RATIO)))
    rows += 1 - rows % 2
    dx = w / columns
    row_x = [
        np.linspace(0.0, w, columns + 1) if r % 2 == 0
        else np.r_[0.0, (np.arange(columns) + 0.5) * dx, w]
        for r in range(rows + 1)
    ]
    points, starts = [], []
    for r, xs in enumerate(row_x):
        starts.append(len(points))
        points += [(x, r * h / rows, 0.0) for x in xs]
    triangles = []
    for r in range(rows):
        triangles += _strip(row_x[r], row_x[r + 1], starts[r], starts[r + 1])
    return SheetMesh(np.array(points), np.array(triangles, dtype=int))


def _strip(lower: np.ndarray, upper: np.ndarray, lo: int, up: int) -> list[tuple[int, int, int]]:
    """Triangles between two rows, advancing along whichever row's next vertex is nearer."""
    i = j = 0
    out = []
    while i < len(lower) - 1 or j < len(upper) - 1:
        if j == len(upper) - 1 or (i < len(lower) - 1 and lower[i + 1] <= upper[j + 1]):
            out.append((lo + i, lo + i + 1, up + j))
            i += 1
        else:
            out.append((lo + i, up + j + 1, up + j))
            j += 1
    return out
