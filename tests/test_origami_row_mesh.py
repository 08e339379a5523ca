"""The refined mesh: rows of edges straight along a line from outline to outline."""

from collections import Counter

import numpy as np
import pytest

from paperhand.world.row_mesh import rows_along

SQUARE = (0.15, 0.15)
A5 = (0.21, 0.148)


def _angles_deg(points: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    p = points[:, :2]
    out = []
    for k in range(3):
        a, b, c = (p[triangles[:, (k + j) % 3]] for j in range(3))
        u, v = b - a, c - a
        cos = (u * v).sum(1) / np.linalg.norm(u, axis=1) / np.linalg.norm(v, axis=1)
        out.append(np.degrees(np.arccos(np.clip(cos, -1, 1))))
    return np.min(out, axis=0)


def _is_sound(size, mesh) -> None:
    p, t = mesh.points[:, :2], mesh.triangles
    u, v = p[t[:, 1]] - p[t[:, 0]], p[t[:, 2]] - p[t[:, 0]]
    area = (u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]) / 2
    assert area.min() > 0, "every triangle counter-clockwise, none flat"
    assert area.sum() == pytest.approx(size[0] * size[1], rel=1e-9)
    uses = Counter(tuple(sorted(e)) for tri in t for e in ((tri[0], tri[1]), (tri[1], tri[2]),
                                                          (tri[2], tri[0])))
    assert max(uses.values()) <= 2
    assert set(np.unique(t)) == set(range(len(p)))
    for corner in [(0, 0), (size[0], 0), size, (0, size[1])]:
        assert np.linalg.norm(p - np.array(corner), axis=1).min() < 1e-12


def _row_is_a_chain_of_edges(mesh, point, direction) -> float:
    """Fraction of the line's length inside the sheet covered by mesh edges on it."""
    d = np.asarray(direction, float) / np.linalg.norm(direction)
    n = np.array([-d[1], d[0]])
    p = mesh.points[:, :2]
    on = np.abs((p - point) @ n) < 1e-9
    ends = [k for k in range(len(p)) if not on[k] and abs((p[k] - point) @ n) < 0.003
            and (np.isclose(p[k], 0).any() or np.isclose(p[k], p.max(axis=0)).any())]
    on[ends] = True  # a row ending on a corner it passes near
    edges = {tuple(sorted(e)) for tri in mesh.triangles
             for e in ((tri[0], tri[1]), (tri[1], tri[2]), (tri[2], tri[0]))}
    covered = sum(np.linalg.norm(p[a] - p[b]) for a, b in edges if on[a] and on[b])
    ts = (p[on] - point) @ d
    return covered / (ts.max() - ts.min())


@pytest.mark.parametrize(("size", "through", "direction"), [
    (SQUARE, (0.075, 0.075), (1, -1)),
    (SQUARE, (0.0746, 0.0746), (1, -1)),
    (SQUARE, (0.075, 0.075), (1, 0)),
    (SQUARE, (0.075, 0.07), (1, 0.3)),
    (A5, (0.105, 0.074), (148, 210)),
])
def test_rows_run_on_edges_from_outline_to_outline(size, through, direction):
    mesh = rows_along(size, 0.01, np.array(through), np.array(direction, float))
    _is_sound(size, mesh)
    assert _row_is_a_chain_of_edges(mesh, np.array(through), direction) == pytest.approx(1.0, abs=2e-3)
    d = np.asarray(direction, float) / np.linalg.norm(direction)
    n = np.array([-d[1], d[0]])
    assert _row_is_a_chain_of_edges(
        mesh, np.array(through) + n * 0.01 * np.sqrt(3) / 2 * 2, direction) == pytest.approx(1.0, abs=2e-3)
    assert _angles_deg(mesh.points, mesh.triangles).min() > 12


def test_any_line_gives_a_sound_mesh():
    rng = np.random.default_rng(0)
    for k in range(60):
        size = SQUARE if k % 2 else A5
        turn = rng.uniform(0, np.pi)
        through = np.array([rng.uniform(0, size[0]), rng.uniform(0, size[1])])
        _is_sound(size, rows_along(size, 0.01, through, np.array([np.cos(turn), np.sin(turn)])))
