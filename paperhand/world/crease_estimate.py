"""Where the paper wants its crease, from the sheet's shape: for the world's mesh refinement.

Paper folded over onto itself lies on its fixed part turned face down; each folded point then
lies over the fixed part's point that the fold's reflection takes it to, so the crease is
their perpendicular bisector. The fixed part is the paper whose place in the table plane is a
rigid motion of the flat sheet: fitted to the vertices on the table, then to the half that
agrees with it best until it holds within :data:`AGREE_M`, then to every vertex near the
table that agrees with it (paper lifted off
the table by a few millimetres, as the fixed part of a fold is, still lies where the motion
puts it in the plane). The folded points are the vertices far from where that motion would put
them that lie on the fixed part's surface (within :data:`ON_PAPER_M` of it): a point touching
the paper under it stays there as the fold is pressed flat, where a point of the loop above
it does not. Ground truth of the simulator, used only by the world to refine its
own mesh (:mod:`paperhand.world.remesh`); no behaviour sees it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from paperhand.world.sheet_mesh import SheetMesh

ON_TABLE_M = 0.00045
"""A vertex whose centre is this close to the table lies on it (a vertex on the table is one
paper radius, 0.2 mm, up; one on a layer of paper two radii more)."""
MIN_FIXED = 6
"""The fewest vertices the fixed part's motion is fitted to."""
NEAR_TABLE_M = 0.005
"""Vertices this close to the table may be of the fixed part or lie folded on it."""
FOLDED_M = 0.005
"""A vertex this far from where the fixed part's motion puts it was folded over."""
AGREE_M = 0.001
"""A vertex of the fixed part lies within this of the fitted motion."""
ON_PAPER_M = 0.002
"""A folded vertex this close above the fixed part's surface under it lies on it (pressed
layers lie two paper radii, 0.4 mm, apart; a corner held a millimetre or two over the paper
comes down where it is). On a valley fold's state at the first press, 1, 2 or 3 mm put the
crease within 0.02 mm and 0.01° of each other."""


@dataclass(frozen=True)
class CreaseEstimate:
    """A line in the sheet frame (metres): a point on it, its unit direction, how many folded
    vertices it rests on, and how well they agree (their bisectors' largest distance from the
    line, m)."""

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


def _fixed_part(
    flat: np.ndarray, now: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The rigid motion of the fixed part, every vertex's distance from where it puts it, and
    which vertices are of the fixed part (near the table, within :data:`AGREE_M` of it):
    fitted to the vertices on the table, trimmed to the half that agrees best until all agree,
    then refitted on every vertex near the table that agrees with it."""
    chosen = np.flatnonzero(now[:, 2] < ON_TABLE_M)
    for _ in range(6):
        rotation, shift = rigid_fit(flat[chosen], now[chosen, :2])
        miss = np.linalg.norm(flat @ rotation.T + shift - now[:, :2], axis=1)
        if miss[chosen].max() <= AGREE_M or len(chosen) <= MIN_FIXED:
            break
        chosen = chosen[np.argsort(miss[chosen])[: max(len(chosen) // 2, MIN_FIXED)]]
    agree = (now[:, 2] < NEAR_TABLE_M) & (miss < AGREE_M)
    if agree.sum() >= MIN_FIXED:
        rotation, shift = rigid_fit(flat[agree], now[agree, :2])
        miss = np.linalg.norm(flat @ rotation.T + shift - now[:, :2], axis=1)
    return rotation, shift, miss, (now[:, 2] < NEAR_TABLE_M) & (miss < AGREE_M)


def estimate_crease(
    mesh: SheetMesh, sheet_to_world: np.ndarray, now: np.ndarray
) -> CreaseEstimate | None:
    """The crease that the folded vertices imply, or None where none lies folded on the fixed
    part. ``mesh``: the sheet's (flat-sheet frame); ``sheet_to_world``: 3×3 homogeneous 2D
    transform of the sheet's placement; ``now``: the vertices' positions."""
    rest_xy = mesh.points[:, :2]
    flat = rest_xy @ sheet_to_world[:2, :2].T + sheet_to_world[:2, 2]
    if (now[:, 2] < ON_TABLE_M).sum() < MIN_FIXED:
        return None
    rotation, shift, miss, fixed = _fixed_part(flat, now)
    if fixed.sum() < MIN_FIXED:
        return None
    folded, under = [], []
    for v in np.flatnonzero((now[:, 2] < NEAR_TABLE_M) & (miss > FOLDED_M)):
        below = ((now[v, :2] - shift) @ rotation - sheet_to_world[:2, 2]) @ sheet_to_world[:2, :2]
        ids, weights = mesh.locate(below)
        if fixed[ids].all() and now[v, 2] - weights @ now[ids, 2] < ON_PAPER_M:
            folded.append(v)
            under.append(below)
    if not folded:
        return None
    pairs = rest_xy[folded] - np.array(under)
    lengths = np.linalg.norm(pairs, axis=1)
    normal = (pairs * lengths[:, None]).sum(axis=0)
    normal /= np.linalg.norm(normal)
    middles = (rest_xy[folded] + np.array(under)) / 2 @ normal
    offset = float(np.average(middles, weights=lengths**2))
    spread = float(np.abs(middles - offset).max())
    return CreaseEstimate(normal * offset, np.array([-normal[1], normal[0]]), len(folded),
                          spread)
