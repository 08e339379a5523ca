"""Where the paper wants its crease, from the sheet's shape: for the world's mesh refinement.

Paper folded over onto itself lies flat on its fixed part; each folded point then lies over
the fixed part's point that the fold's reflection takes it to, so the crease is their
perpendicular bisector. The fixed part is the paper that lies on the table as a rigid motion
of the flat sheet (fitted, then refitted on the vertices that agree with it); the folded
points are the vertices lying on it, face down, far from where that motion would put them.
Ground truth of the simulator, used only by the world to refine its own mesh
(:mod:`paperhand.world.remesh`); no behaviour sees it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

FLAT_M = 0.00045
"""A vertex whose centre is this close to the table lies on it (a vertex on the table is one
paper radius, 0.2 mm, up; one on a layer of paper two radii more)."""
LAYER_M = 0.0016
"""A folded vertex this close to the table lies on the fixed part."""
FOLDED_M = 0.005
"""A vertex this far from where the fixed part's motion puts it was folded over."""
AGREE_M = 0.001
"""A vertex of the fixed part lies within this of the fitted motion."""


@dataclass(frozen=True)
class CreaseEstimate:
    """A line in the sheet frame (metres): a point on it, its unit direction, and how well the
    folded points agree (the largest spread of their bisectors from the line, m)."""

    point: np.ndarray
    direction: np.ndarray
    folded_vertices: int
    spread_m: float


def rigid_fit(rest: np.ndarray, now: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rotation and translation that take 2D points ``rest`` nearest to ``now`` (Kabsch)."""
    rc, nc = rest.mean(axis=0), now.mean(axis=0)
    u, _, vt = np.linalg.svd((rest - rc).T @ (now - nc))
    turn = np.diag([1.0, np.sign(np.linalg.det(vt.T @ u.T))])
    rotation = vt.T @ turn @ u.T
    return rotation, nc - rotation @ rc


def estimate_crease(
    rest_xy: np.ndarray, sheet_to_world: np.ndarray, now: np.ndarray
) -> CreaseEstimate | None:
    """The crease that the folded vertices imply, or None where none lies folded on the fixed
    part. ``rest_xy``: vertices on the flat sheet (sheet frame); ``sheet_to_world``: 3×3
    homogeneous 2D transform of the sheet's placement; ``now``: the vertices' positions."""
    flat_world = rest_xy @ sheet_to_world[:2, :2].T + sheet_to_world[:2, 2]
    on_table = now[:, 2] < FLAT_M
    if on_table.sum() < 3:
        return None
    fixed = on_table
    for _ in range(3):
        rotation, shift = rigid_fit(flat_world[fixed], now[fixed, :2])
        placed = flat_world @ rotation.T + shift
        miss = np.linalg.norm(placed - now[:, :2], axis=1)
        fixed = on_table & (miss < AGREE_M)
        if fixed.sum() < 3:
            return None
    folded = np.flatnonzero((now[:, 2] < LAYER_M) & (miss > FOLDED_M))
    if folded.size == 0:
        return None
    # the fixed part's flat-sheet point under each folded vertex, in the sheet frame
    under_world = (now[folded, :2] - shift) @ rotation
    under = (under_world - sheet_to_world[:2, 2]) @ sheet_to_world[:2, :2]
    pairs = rest_xy[folded] - under
    lengths = np.linalg.norm(pairs, axis=1)
    normal = (pairs * lengths[:, None]).sum(axis=0)
    normal /= np.linalg.norm(normal)
    middles = (rest_xy[folded] + under) / 2 @ normal
    offset = float(np.average(middles, weights=lengths**2))
    direction = np.array([-normal[1], normal[0]])
    spread = float(np.abs(middles - offset).max())
    return CreaseEstimate(normal * offset, direction, int(folded.size), spread)
