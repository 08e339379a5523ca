"""Ground truth of a fold on the lattice mesh: the crease's distance from the ideal line, the
span it covers, and the drift of the part that should stay put."""

import numpy as np

from paperhand.world.fold_truth import FoldLine, LayerOrder, crease_report, fixed_part_drift_mm
from paperhand.world.sheet_mesh import lattice

SIZE = (0.15, 0.15)
SPACING = 0.01


def _edges(mesh):
    pairs = set()
    for t in mesh.triangles:
        for a, b in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0])):
            pairs.add((min(a, b), max(a, b)))
    return np.array(sorted(pairs))


def test_no_diagonal_or_midline_of_the_square_lies_on_mesh_edges():
    mesh = lattice(SIZE, SPACING)
    edges = _edges(mesh)
    for bring, onto in (((0.15, 0.15), (0, 0)), ((0.15, 0), (0, 0.15)), ((0.15, 0), (0, 0)),
                        ((0, 0.15), (0, 0))):
        line = FoldLine.between(np.array(bring), np.array(onto), SIZE)
        side = line.side(mesh.points)
        on = np.abs(side) < 1e-4
        interior = [e for e in edges if on[e].all()
                    and not np.isclose(mesh.points[e, 0], [0, 0]).all()
                    and not np.isclose(mesh.points[e, 0], [0.15, 0.15]).all()]
        assert not interior, f"{bring}->{onto}: {len(interior)} mesh edges on the fold line"


def test_crease_report_measures_a_zigzag_crease_against_the_line():
    mesh = lattice(SIZE, SPACING)
    edges = _edges(mesh)
    line = FoldLine.between(np.array([0.15, 0.15]), np.array([0.0, 0.0]), SIZE)
    mid = (mesh.points[edges[:, 0], :2] + mesh.points[edges[:, 1], :2]) / 2
    distance = np.abs(line.side(np.c_[mid, np.zeros(len(mid))]))
    zigzag = [int(i) for i in np.flatnonzero(distance < 0.4 * SPACING)]
    far = int(np.argmax(distance))
    report = crease_report(line, mesh.points, edges, [*zigzag, far], SPACING)
    assert report["crease_formed"] and report["crease_span_fraction"] > 0.9
    assert report["crease_line_error_mm"] < 10 and report["stray_creased_edges"] == 1
    assert report["crease_line_error_max_mm"] > 50
    empty = crease_report(line, mesh.points, edges, [], SPACING)
    assert not empty["crease_formed"] and empty["creased_edges"] == 0


def test_an_ideal_fold_moves_the_fixed_part_by_nothing():
    mesh = lattice(SIZE, SPACING)
    line = FoldLine.between(np.array([0.15, 0.15]), np.array([0.0, 0.0]), SIZE)
    start = mesh.points.copy()
    folded = start.copy()
    moving = line.side(start) > 0
    folded[moving, :2] -= 2 * line.side(start)[moving, None] * line.normal  # mirror the flap
    assert fixed_part_drift_mm(line, mesh.points, start, folded, SPACING) < 1e-9
    slid = folded + np.array([0.004, 0.0, 0.0])
    assert abs(fixed_part_drift_mm(line, mesh.points, start, slid, SPACING) - 4.0) < 1e-6


def _folded_onto_a(mesh, lift_m):
    """The sheet folded flat along B-D, C's half reflected over A's, ``lift_m`` above it."""
    line = FoldLine.between(np.array([0.15, 0.15]), np.array([0.0, 0.0]), SIZE)
    x = mesh.points.copy()
    moving = line.side(x) > 0
    x[moving, :2] -= 2 * np.outer(line.side(x)[moving], line.normal)
    x[moving, 2] += lift_m
    return line, x


def test_layer_order_counts_the_checks_where_the_flap_lies_under_the_fixed_part():
    mesh = lattice(SIZE, SPACING)
    line, above = _folded_onto_a(mesh, 0.0004)
    _, below = _folded_onto_a(mesh, -0.0003)
    xy = mesh.points[:, :2]
    interior = np.flatnonzero(((xy > 1e-6) & (xy < np.array(SIZE) - 1e-6)).all(axis=1))
    order = LayerOrder(line, mesh.points, mesh.triangles, interior, SPACING)
    order.check(mesh.points)  # flat: nothing overlaps
    order.check(above)
    assert order.report()["layer_crossed_checks"] == 0
    assert abs(order.report()["layer_gap_min_mm"] - 0.4) < 1e-6
    order.check(below)
    report = order.report()
    assert report["layer_checks"] == 3 and report["layer_crossed_checks"] == 1
    assert abs(report["layer_gap_min_mm"] + 0.3) < 1e-6
