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
    lies on it: interior vertices more than one mesh spacing on either side of the crease,
    paired where they overlap within ``overlap_m`` in the table plane while both lie within
    ``low_m`` of the table. A pair whose moving vertex is below its fixed one there has crossed
    (paper passed through paper). Higher up, or at the sheet's edge, a layer may legitimately
    wrap round another (a corner hanging past the sheet's edge onto the table)."""

    def __init__(self, line: FoldLine, rest: np.ndarray, interior: np.ndarray, spacing_m: float,
                 overlap_m: float = 0.0025, low_m: float = 0.002) -> None:
        side = line.side(rest)
        inside = np.zeros(len(rest), dtype=bool)
        inside[interior] = True
        self.moving = np.flatnonzero((side > spacing_m) & inside)
        self.fixed = np.flatnonzero((side < -spacing_m) & inside)
        self.overlap_m, self.low_m = overlap_m, low_m
        self.checks = 0
        self.crossed_checks = 0
        self.least_gap_m = float("inf")

    def check(self, vertices: np.ndarray) -> None:
        self.checks += 1
        up, down = vertices[self.moving], vertices[self.fixed]
        up, down = up[up[:, 2] < self.low_m], down[down[:, 2] < self.low_m]
        apart = np.linalg.norm(up[:, None, :2] - down[None, :, :2], axis=2)
        i, j = np.nonzero(apart < self.overlap_m)
        if i.size == 0:
            return
        gap = float((up[i, 2] - down[j, 2]).min())
        self.least_gap_m = min(self.least_gap_m, gap)
        if gap < 0:
            self.crossed_checks += 1

    def report(self) -> dict[str, float | int]:
        least = self.least_gap_m if np.isfinite(self.least_gap_m) else float("nan")
        return {"layer_checks": self.checks, "layer_crossed_checks": self.crossed_checks,
                "layer_gap_min_mm": least * 1000}
