"""How flat a plate can press a diagonal fold, by the sheet's mesh.

A sheet of the origami world's paper (15 cm, the world's own `sheet_body` on each mesh) lies
on a table. Its corner C is carried over onto A along the arc of a fold about the B-D diagonal
(a `connect` equality to a mocap body, as the pinch holds a corner; A is held the same way), and
lowered onto A, so the fold is exactly the one the valley fold makes. A plate (a box that slides
only up and down, 240 × 90 mm, laid along the diagonal) then comes down on the fold from above
and presses it with its weight, C still held on A, and the plate's height says how flat the
two layers and their nose were pressed: two flat layers put its underside 0.8 mm up. Each row
also gives the highest paper under the plate, and how far from the fold line it lies on the flat
sheet and now (negative: on A's side).

    python bench/fold_flatness.py [--meshes grid grid-across lattice aligned rows cut refined]
                                  [--plate-n 2.9] [--spacing-mm 10] [--turn-deg 0]
                                  [--offset-mm 0] [--self-contact triangles|vertices]

Meshes:
- ``grid``: square cells each split along their B-D diagonal, so the fold line and every line
  parallel to it lie on mesh edges (the mesh "built for the fold");
- ``grid-across``: the same cells split along their A-C diagonal, across the fold: mesh lines
  run at 0°, 90° and 45° to the fold, none along it;
- ``lattice``: the world's lattice (`sheet_mesh.lattice`), on which no diagonal lies;
- ``aligned``: a lattice like the world's but turned so that its rows run along the fold
  (``--turn-deg`` off it), one row on the fold line;
- ``rows``: the turned lattice with every row cut through to the outline (``--snap-mm``);
- ``cut``: the lattice with the B-D diagonal cut into it (triangles it crosses split along it;
  vertices within ``--snap-mm`` of it count as on it, so no sliver forms), so the fold line
  alone lies on mesh edges;
- ``refined``: the world's lattice, re-meshed as the origami world does where the paper is
  first pressed while bent: once C lies on A, rows along the crease that C's place implies
  (`crease_estimate`, `row_mesh.rows_along`), the simulation carried over (`remesh`); the
  row ``--offset-mm`` farther toward C than that, to show how near the paper's crease the row
  must lie.

No crease forms (nothing presses one edge hard enough), so this measures the mesh alone: a
paper loop squashed flat rolls its nose across the sheet to the fold line, and bends tight only
where mesh edges run along it.
"""

from __future__ import annotations

import argparse
import json
import time

import paperhand  # noqa: F401  (sets MUJOCO_GL before MuJoCo loads)

# isort: split
import cv2
import mujoco
import numpy as np

from paperhand.robots.dual_arm import CONTACT_SOLIMP, CONTACT_SOLREF
from paperhand.sheet import SheetSpec
from paperhand.world.crease_estimate import estimate_crease
from paperhand.world.paper_sheet import PaperMaterial, compile_model, sheet_assets, sheet_body
from paperhand.world.remesh import carry_over
from paperhand.world.row_mesh import rows_along
from paperhand.world.sheet_mesh import SheetMesh, lattice

SIDE_M = 0.15
PAPER = PaperMaterial()
SHEET = SheetSpec(size_mm=(SIDE_M * 1000, SIDE_M * 1000))
MIDDLE = np.full(2, SIDE_M / 2)
ACROSS = np.array([1.0, 1.0]) / np.sqrt(2)
"""Unit normal of the B-D fold line, toward C."""
LAYERS_M = 0.0008
"""Underside of a plate on two flat layers: two paper thicknesses of collision radius each."""


def grid(cells: int, along_fold: bool = True) -> SheetMesh:
    """Square cells split along their B-D diagonal (parallel to the fold) or their A-C one."""
    xs = np.linspace(0.0, SIDE_M, cells + 1)
    points = np.array([(x, y, 0.0) for y in xs for x in xs])
    triangles = []
    for j in range(cells):
        for i in range(cells):
            a, b = j * (cells + 1) + i, j * (cells + 1) + i + 1
            c, d = b + cells + 1, a + cells + 1
            triangles += [(a, b, d), (b, c, d)] if along_fold else [(a, b, c), (a, c, d)]
    return SheetMesh(points, np.array(triangles))


def _rows(spacing_m: float, turn_deg: float) -> tuple[np.ndarray, np.ndarray, float]:
    """The turned lattice's row direction, the unit normal to its rows, and the row height."""
    angle = np.radians(-45.0 + turn_deg)
    along, up = np.array([np.cos(angle), np.sin(angle)]), np.array([-np.sin(angle), np.cos(angle)])
    return along, up, spacing_m * np.sqrt(3) / 2


def aligned(spacing_m: float, turn_deg: float) -> SheetMesh:
    """A near-equilateral lattice whose rows run along the B-D diagonal (turned by
    ``turn_deg``), one row on it, Delaunay-triangulated (OpenCV's `Subdiv2D`) with points every
    spacing along the sheet's outline and none within 0.45 spacing of it."""
    along, up, row = _rows(spacing_m, turn_deg)
    count = int(SIDE_M * np.sqrt(2) / row) + 2
    grid_points = np.array([
        MIDDLE + along * (k + 0.5 * (r % 2)) * spacing_m + up * r * row
        for r in range(-count, count + 1) for k in range(-count, count + 1)
    ])
    margin = 0.45 * spacing_m
    inner = grid_points[((grid_points > margin) & (grid_points < SIDE_M - margin)).all(axis=1)]
    corners = np.array([(0, 0), (SIDE_M, 0), (SIDE_M, SIDE_M), (0, SIDE_M)], float)
    per_side = round(SIDE_M / spacing_m)
    outline = [a + (b - a) * k / per_side for a, b in zip(corners, np.roll(corners, -1, axis=0),
                                                          strict=True) for k in range(per_side)]
    points = np.vstack([outline, inner])
    scale = 1e4
    subdivision = cv2.Subdiv2D((-1, -1, round(SIDE_M * scale) + 3, round(SIDE_M * scale) + 3))
    for x, y in points:
        subdivision.insert((float(x * scale), float(y * scale)))
    triangles = []
    for corners_xy in subdivision.getTriangleList().reshape(-1, 3, 2) / scale:
        if (corners_xy < -1e-9).any() or (corners_xy > SIDE_M + 1e-9).any():
            continue
        ids = [int(np.argmin(np.linalg.norm(points - q, axis=1))) for q in corners_xy]
        a, b, c = points[ids]
        if np.cross(np.r_[b - a, 0.0], np.r_[c - a, 0.0])[2] < 0:
            ids = [ids[0], ids[2], ids[1]]
        triangles.append(ids)
    return SheetMesh(np.c_[points, np.zeros(len(points))], np.array(triangles))


def cut(mesh: SheetMesh, point: np.ndarray, direction: np.ndarray, snap_m: float) -> SheetMesh:
    """The mesh with the line through ``point`` along ``direction`` cut into it."""
    normal = np.array([-direction[1], direction[0]]) / np.linalg.norm(direction)
    side = (mesh.points[:, :2] - point) @ normal
    sign = np.where(np.abs(side) < snap_m, 0, np.sign(side)).astype(int)
    points, crossings = list(mesh.points), {}

    def crossing(a: int, b: int) -> int:
        key = (min(a, b), max(a, b))
        if key not in crossings:
            t = side[key[0]] / (side[key[0]] - side[key[1]])
            crossings[key] = len(points)
            points.append((1 - t) * mesh.points[key[0]] + t * mesh.points[key[1]])
        return crossings[key]

    triangles = []
    for triangle in mesh.triangles:
        s = sign[triangle]
        if not ((s > 0).any() and (s < 0).any()):
            triangles.append(tuple(triangle))
        elif (s == 0).any():
            a, b, c = np.roll(triangle, -int(np.flatnonzero(s == 0)[0]))
            m = crossing(b, c)
            triangles += [(a, b, m), (a, m, c)]
        else:
            a, b, c = np.roll(triangle, -int(np.flatnonzero(s != np.sign(s.sum()))[0]))
            ab, ac = crossing(a, b), crossing(a, c)
            triangles += [(a, ab, ac), (ab, b, c), (ab, c, ac)]
    return SheetMesh(np.array(points), np.array(triangles))


def rows_cut(mesh: SheetMesh, spacing_m: float, turn_deg: float, snap_m: float) -> SheetMesh:
    """The turned lattice with every row line cut through to the sheet's outline, so that each
    runs on mesh edges from edge to edge (the lattice's own rows stop short of the outline,
    where the triangulation meets the outline's points)."""
    along, up, row = _rows(spacing_m, turn_deg)
    count = int(SIDE_M * np.sqrt(2) / 2 / row) + 1
    for r in range(-count, count + 1):
        mesh = cut(mesh, MIDDLE + up * r * row, along, snap_m)
    return mesh


def scene(mesh: SheetMesh, carried: int, held: int, plate_kg: float,
          material: PaperMaterial = PAPER) -> str:
    """The table, the world's sheet on ``mesh`` (`sheet_body`), the two mocap holds and the
    plate."""
    plate_xy = MIDDLE - ACROSS * 0.01
    contact = f'solimp="{CONTACT_SOLIMP}" solref="{CONTACT_SOLREF}"'
    return f"""<mujoco><option timestep="0.001" integrator="discrete" solver="Newton"
      cone="elliptic" impratio="10" tolerance="1e-8"><flag refsafe="disable"/></option>
    <asset>{sheet_assets(SHEET)}</asset>
    <worldbody>
      <geom type="plane" size="0.4 0.4 0.01" friction="0.4" priority="1" contype="2"
        conaffinity="2" {contact}/>
      <body name="carrier" mocap="true" pos="{SIDE_M} {SIDE_M} 0.0002"/>
      <body name="anchor" mocap="true" pos="0 0 0.0002"/>
      <body name="plate" pos="{plate_xy[0]} {plate_xy[1]} 0" quat="0.9238795 0 0 0.3826834">
        <joint name="lift" type="slide" axis="0 0 1" damping="60"/>
        <geom type="box" size="0.045 0.12 0.003" mass="{plate_kg}" contype="2" conaffinity="2"
          friction="0.5" {contact}/></body>
      {sheet_body(SHEET, np.array([0.0, 0.0, 0.0002]), 0.0, mesh, material)}
    </worldbody>
    <equality>
      <connect body1="paper_{carried}" body2="carrier" anchor="0 0 0" solref="0.002 1"/>
      <connect body1="paper_{held}" body2="anchor" anchor="0 0 0" solref="0.002 1"/>
    </equality></mujoco>"""


def _corners(mesh: SheetMesh) -> dict[str, int]:
    return {name: int(np.argmin(np.linalg.norm(mesh.points[:, :2] - xy, axis=1)))
            for name, xy in (("A", (0.0, 0.0)), ("C", (SIDE_M, SIDE_M)))}


def _compile(mesh: SheetMesh, plate_n: float, material: PaperMaterial
             ) -> tuple[mujoco.MjModel, mujoco.MjData]:
    corner = _corners(mesh)
    model = compile_model(scene(mesh, corner["C"], corner["A"], plate_n / 9.81, material),
                          material)
    return model, mujoco.MjData(model)


def press(mesh: SheetMesh, plate_n: float, refine_offset_m: float | None = None,
          spacing_m: float = 0.01, material: PaperMaterial = PAPER) -> dict[str, float]:
    model, data = _compile(mesh, plate_n, material)
    start = time.perf_counter()
    refined: dict[str, float] = {}

    def steps(count: int, plate_up: bool = True) -> None:
        lift, lift_dof = model.joint("lift").qposadr[0], model.joint("lift").dofadr[0]
        for _ in range(count):
            if plate_up:
                data.qpos[lift], data.qvel[lift_dof] = 0.15, 0.0
            mujoco.mj_step(model, data)

    reach = float((np.array([SIDE_M, SIDE_M]) - MIDDLE) @ ACROSS)
    steps(100)
    arc_steps = 2000
    for k in range(1, arc_steps + 1):
        angle = 0.985 * np.pi * k / arc_steps
        xy = MIDDLE + ACROSS * reach * np.cos(angle)
        data.mocap_pos[0] = [*xy, 0.0002 + reach * np.sin(angle) + 0.004 * angle / np.pi]
        steps(1)
    lowered_from = data.mocap_pos[0].copy()
    for k in range(1, 501):
        data.mocap_pos[0] = lowered_from + (np.array([0.0, 0.0, LAYERS_M]) - lowered_from) * k / 500
        steps(1)
    if refine_offset_m is not None:
        estimate = estimate_crease(mesh, np.eye(3), data.flexvert_xpos.copy())
        if estimate is None:
            raise SystemExit("nothing lies folded on the sheet: no crease to refine along")
        normal = np.array([-estimate.direction[1], estimate.direction[0]])
        through = estimate.point + normal * refine_offset_m * np.sign(normal @ ACROSS)
        old = (model, data, 0, mesh)
        mesh = rows_along((SIDE_M, SIDE_M), spacing_m, through, estimate.direction)
        model, data = _compile(mesh, plate_n, material)
        carry_over(old, (model, data, 0, mesh))
        refined = {
            "row_from_fold_line_mm": round(float((through - MIDDLE) @ ACROSS) * 1000, 2),
            "row_angle_to_fold_deg": round(float(np.degrees(np.arccos(
                abs(estimate.direction @ np.array([1.0, -1.0]) / np.sqrt(2))))), 3),
            "refined_vertices": len(mesh.points),
        }
    corner = _corners(mesh)
    vertices = data.flexvert_xpos
    lift, lift_dof = model.joint("lift").qposadr[0], model.joint("lift").dofadr[0]
    plate = model.body("plate").id
    band = np.abs((mesh.points[:, :2] - MIDDLE) @ ACROSS) < 0.015
    loop_mm = float(vertices[band, 2].max() * 1000)
    data.qpos[lift], data.qvel[lift_dof] = 0.08, 0.0
    steps(3000, plate_up=False)
    c_to_a = np.linalg.norm(vertices[corner["C"]] - vertices[corner["A"]])
    now_across = (vertices[:, :2] - MIDDLE) @ ACROSS
    under = (now_across > -0.055) & (now_across < 0.035)
    top = int(np.argmax(np.where(under, vertices[:, 2], -np.inf)))
    return {
        "vertices": len(mesh.points),
        "loop_before_press_mm": round(loop_mm, 1),
        "plate_underside_mm": round(float(data.xpos[plate][2] - 0.003) * 1000, 2),
        "paper_within_15mm_of_fold_max_mm": round(float(vertices[band, 2].max() * 1000), 2),
        "C_to_A_mm": round(float(c_to_a * 1000), 2),
        "highest_under_plate": {
            "height_mm": round(float(vertices[top, 2] * 1000), 2),
            "from_fold_line_flat_mm": round(float((mesh.points[top, :2] - MIDDLE) @ ACROSS) * 1000, 1),
            "from_fold_line_now_mm": round(float(now_across[top]) * 1000, 1),
        },
        **refined,
        "wall_s": round(time.perf_counter() - start, 1),
    }



def mesh_named(name: str, spacing_m: float, snap_m: float, turn_deg: float) -> SheetMesh:
    if name in ("grid", "grid-across"):
        return grid(round(SIDE_M / spacing_m), along_fold=name == "grid")
    if name == "aligned":
        return aligned(spacing_m, turn_deg)
    if name == "rows":
        return rows_cut(aligned(spacing_m, turn_deg), spacing_m, turn_deg, snap_m)
    if name in ("lattice", "refined"):
        return lattice((SIDE_M, SIDE_M), spacing_m)
    if name == "cut":
        return cut(lattice((SIDE_M, SIDE_M), spacing_m), MIDDLE, np.array([1.0, -1.0]), snap_m)
    raise SystemExit(f"unknown mesh {name!r}: expected grid, grid-across, lattice, aligned, rows, "
                     "cut or refined")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--meshes", nargs="+", default=["grid", "lattice", "cut"])
    parser.add_argument("--spacing-mm", type=float, default=10.0)
    parser.add_argument("--snap-mm", type=float, default=1.0)
    parser.add_argument("--plate-n", type=float, default=2.9)
    parser.add_argument("--turn-deg", type=float, default=0.0,
                        help="the aligned lattice's rows this far off the fold line")
    parser.add_argument("--offset-mm", type=float, default=0.0,
                        help="the refined mesh's row this far toward C from the crease it found")
    parser.add_argument("--self-contact", choices=("triangles", "vertices"),
                        default=PAPER.self_contact, help="how the sheet meets itself")
    args = parser.parse_args()
    material = PaperMaterial(self_contact=args.self_contact)
    for name in args.meshes:
        mesh = mesh_named(name, args.spacing_mm / 1000, args.snap_mm / 1000, args.turn_deg)
        row = {"mesh": name, "spacing_mm": args.spacing_mm, "plate_n": args.plate_n,
               "self_contact": args.self_contact}
        offset = args.offset_mm / 1000 if name == "refined" else None
        print(json.dumps(row | press(mesh, args.plate_n, offset, args.spacing_mm / 1000,
                                     material)), flush=True)


if __name__ == "__main__":
    main()
