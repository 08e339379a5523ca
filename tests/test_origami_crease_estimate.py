"""The crease a part folded onto the sheet implies, from vertex positions alone."""

import numpy as np
import pytest

from paperhand.world.crease_estimate import estimate_crease
from paperhand.world.sheet_mesh import lattice


def _placement(yaw: float, shift: tuple[float, float]) -> np.ndarray:
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s, shift[0]], [s, c, shift[1]], [0, 0, 1.0]])


def _folded(rest: np.ndarray, point, normal, placement, fold_extra=0.0) -> np.ndarray:
    """Flat-folded positions: the part on the normal's side reflected onto the rest, lying
    one layer up (a loop's nose and a lifted part are left out by the caller)."""
    side = (rest - point) @ normal
    sheet = rest.copy()
    moving = side > 0
    sheet[moving] = rest[moving] - 2 * side[moving, None] * normal + fold_extra
    world = sheet @ placement[:2, :2].T + placement[:2, 2]
    z = np.where(moving, 0.0006, 0.0002)
    return np.c_[world, z]


@pytest.mark.parametrize(("point", "normal"), [
    ((0.075, 0.075), (1, 1)),
    ((0.07, 0.081), (1, 1.08)),
    ((0.06, 0.075), (1, 0)),
])
def test_a_flat_fold_gives_its_crease(point, normal):
    mesh = lattice((0.15, 0.15), 0.01)
    rest = mesh.points[:, :2]
    normal = np.array(normal, float) / np.linalg.norm(normal)
    placement = _placement(0.07, (0.01, -0.02))
    estimate = estimate_crease(mesh, placement, _folded(rest, np.array(point), normal, placement))
    assert estimate is not None
    assert abs(estimate.direction @ normal) < 1e-4
    assert abs((estimate.point - np.array(point)) @ normal) < 1e-5
    assert estimate.spread_m < 1e-5


def test_only_the_corner_lying_on_the_sheet_is_enough():
    mesh = lattice((0.15, 0.15), 0.01)
    rest = mesh.points[:, :2]
    normal = np.array([1.0, 1.0]) / np.sqrt(2)
    placement = _placement(-0.03, (0.0, 0.0))
    now = _folded(rest, np.array([0.075, 0.075]), normal, placement)
    corner = int(np.argmin(np.linalg.norm(rest - 0.15, axis=1)))
    lifted = ((rest - 0.075) @ normal > 0) & (np.arange(len(rest)) != corner)
    now[lifted, 2] = 0.02
    estimate = estimate_crease(mesh, placement, now)
    assert estimate is not None and estimate.folded_vertices == 1
    assert np.degrees(np.arccos(abs(estimate.direction @ normal))) == pytest.approx(90, abs=1e-6)


def test_nothing_folded_gives_no_estimate():
    mesh = lattice((0.15, 0.15), 0.01)
    rest = mesh.points[:, :2]
    placement = _placement(0.1, (0.02, 0.0))
    flat = np.c_[rest @ placement[:2, :2].T + placement[:2, 2], np.full(len(rest), 0.0002)]
    assert estimate_crease(mesh, placement, flat) is None
    lifted = flat.copy()
    lifted[(rest @ np.array([1.0, 1.0])) > 0.15, 2] = 0.03
    assert estimate_crease(mesh, placement, lifted) is None
