"""Ground truth of a fold, from the sheet's rest mesh: where the crease formed against the ideal
fold line, and how far the part that should stay put moved. For evaluation only."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class FoldLine:
    """The ideal crease of a fold bringing ``bring`` onto ``onto`` (sheet frame, metres): their
    perpendicular bisector, clipped to the sheet."""

    mid: np.ndarray
    normal: np.ndarray
    """Unit vector from the crease toward the moving side."""
    ends: tuple[np.ndarray, np.ndarray]

    @classmethod
    def between(cls, bring: np.ndarray, onto: np.ndarray, size_m: tuple[float, float]) -> FoldLine:
        mid = (bring + onto) / 2
        normal = (bring - onto) / np.linalg.norm(bring - onto)
        along = np.array([-normal[1], normal[0]])
        ts = []
        for axis, limit in ((0, 0.0), (0, size_m[0]), (1, 0.0), (1, size_m[1])):
            if abs(along[axis]) > 1e-12:
                t = (limit - mid[axis]) / along[axis]
                p = mid + t * along
                if -1e-9 <= p[0] <= size_m[0] + 1e-9 and -1e-9 <= p[1] <= size_m[1] + 1e-9:
                    ts.append(t)
        return cls(mid, normal, (mid + min(ts) * along, mid + max(ts) * along))

    def side(self, points: np.ndarray) -> np.ndarray:
        """Signed distance of sheet points from the line, positive on the moving side."""
        return (points[:, :2] - self.mid) @ self.normal


def crease_report(
    line: FoldLine, rest: np.ndarray, edges: np.ndarray, creased: list[int], spacing_m: float
) -> dict[str, float | int | bool]:
    """Creased edges against the ideal line: their midpoints' distance from it (mean, max),
    the fraction of the line's length that creased edges within one mesh spacing of it span,
    and how many creased edges lie farther out (stray)."""
    length = float(np.linalg.norm(line.ends[1] - line.ends[0]))
    if not creased:
        return {"creased_edges": 0, "crease_line_error_mm": float("nan"),
                "crease_line_error_max_mm": float("nan"), "crease_span_fraction": 0.0,
                "stray_creased_edges": 0, "crease_formed": False}
    e = edges[creased]
    a, b = rest[e[:, 0], :2], rest[e[:, 1], :2]
    distance = np.abs(line.side((a + b) / 2))
    near = distance <= spacing_m
    along = (line.ends[1] - line.ends[0]) / length
    covered = np.zeros(max(1, round(length * 1000)), dtype=bool)
    for p, q in zip(a[near], b[near], strict=True):
        s = sorted(((p - line.ends[0]) @ along, (q - line.ends[0]) @ along))
        covered[int(max(0.0, s[0]) * 1000) : int(np.ceil(min(length, s[1]) * 1000))] = True
    span = float(covered.mean())
    return {
        "creased_edges": len(creased),
        "crease_line_error_mm": float(distance.mean() * 1000),
        "crease_line_error_max_mm": float(distance.max() * 1000),
        "crease_span_fraction": span,
        "stray_creased_edges": int((~near).sum()),
        "crease_formed": span >= 0.8,
    }


def fixed_part_drift_mm(line: FoldLine, rest: np.ndarray, start: np.ndarray,
                        now: np.ndarray, spacing_m: float) -> float:
    """Mean in-plane displacement of the vertices that should stay put: those more than one
    mesh spacing on the fixed side of the crease. An ideal fold that slides nothing gives 0."""
    fixed = line.side(rest) < -spacing_m
    return float(np.linalg.norm(now[fixed, :2] - start[fixed, :2], axis=1).mean() * 1000)


class LayerOrder:
    """Watches, step after step, that the moving part stays above the fixed part wherever it
    lies on it. Each interior vertex of the moving part (more than one mesh spacing from the
    crease) is measured against the fixed part's surface right under it: the interior triangle
    of the fixed part (all three vertices interior and more than one spacing on the other side)
    that contains it in the table plane, interpolated there, where both lie within ``low_m`` of
    the table. A vertex below that surface has crossed (paper passed through paper); pressed
    flat it lies two paper radii above it. Higher up, a layer may legitimately wrap round
    another; at the fixed part's free edge, which can lift, the flap's edge may slip under it
    without passing through; beyond that edge there is nothing to be below."""

    def __init__(self, line: FoldLine, rest: np.ndarray, triangles: np.ndarray,
                 interior: np.ndarray, spacing_m: float, low_m: float = 0.002) -> None:
        side = line.side(rest)
        inside = np.zeros(len(rest), dtype=bool)
        inside[interior] = True
        self.line, self.rest = line, rest
        self.moving = np.flatnonzero((side > spacing_m) & inside)
        fixed = (side[triangles] < -spacing_m) & inside[triangles]
        self.triangles = triangles[fixed.all(axis=1)]
        self.low_m = low_m
        self.checks = 0
        self.crossed_checks = 0
        self.least_gap_m = float("inf")
        self.first_crossed_s = float("nan")
        self.deepest: tuple[float, np.ndarray] | None = None

    def carried_to(self, rest: np.ndarray, triangles: np.ndarray, interior: np.ndarray,
                   spacing_m: float) -> LayerOrder:
        """The same watch, with what it has seen so far, on a sheet with a new mesh."""
        watch = LayerOrder(self.line, rest, triangles, interior, spacing_m, self.low_m)
        watch.checks, watch.crossed_checks = self.checks, self.crossed_checks
        watch.least_gap_m, watch.first_crossed_s = self.least_gap_m, self.first_crossed_s
        watch.deepest = self.deepest
        return watch

    def check(self, vertices: np.ndarray, time_s: float = float("nan")) -> None:
        self.checks += 1
        moving = self.moving[vertices[self.moving, 2] < self.low_m]
        triangles = self.triangles[(vertices[self.triangles, 2] < self.low_m).all(axis=1)]
        if moving.size == 0 or triangles.size == 0:
            return
        p = vertices[moving, None, :2]
        a, b, c = (vertices[triangles[:, k], None, :].transpose(1, 0, 2) for k in range(3))
        v0, v1, v2 = b[..., :2] - a[..., :2], c[..., :2] - a[..., :2], p - a[..., :2]
        denom = v0[..., 0] * v1[..., 1] - v0[..., 1] * v1[..., 0]
        with np.errstate(divide="ignore", invalid="ignore"):
            u = (v2[..., 0] * v1[..., 1] - v2[..., 1] * v1[..., 0]) / denom
            w = (v0[..., 0] * v2[..., 1] - v0[..., 1] * v2[..., 0]) / denom
        under = (u >= 0) & (w >= 0) & (u + w <= 1) & (np.abs(denom) > 1e-12)
        i, j = np.nonzero(under)
        if i.size == 0:
            return
        surface = ((1 - u - w) * a[..., 2] + u * b[..., 2] + w * c[..., 2])[i, j]
        gaps = vertices[moving[i], 2] - surface
        k = int(np.argmin(gaps))
        gap = float(gaps[k])
        if gap < self.least_gap_m:
            self.least_gap_m = gap
            if gap < 0:
                self.deepest = (time_s, self.rest[moving[i[k]], :2].copy())
        if gap < 0:
            self.crossed_checks += 1
            if self.crossed_checks == 1:
                self.first_crossed_s = time_s

    def report(self) -> dict[str, object]:
        least = self.least_gap_m if np.isfinite(self.least_gap_m) else float("nan")
        out: dict[str, object] = {"layer_checks": self.checks,
                                  "layer_crossed_checks": self.crossed_checks,
                                  "layer_gap_min_mm": least * 1000}
        if self.deepest is not None:
            out["layer_crossed_first_s"] = self.first_crossed_s
            out["layer_crossed_deepest"] = {
                "time_s": self.deepest[0],
                "rest_xy_mm": [float(v * 1000) for v in self.deepest[1]],
            }
        return out
