"""Where a fold's presses land on the paper, against where the paper is bent.

A crease forms only where a finger presses the triangles around a sharply bent edge
(`CreaseRule`), so a press that lands a few centimetres of paper away from the fold's nose
creases nothing, however hard it presses. This runs one episode of a fold task and, every
``--every-s`` while the pressing finger (m1, the nail) pushes the sheet with at least
``--min-force-n``, finds by ground truth where on the flat sheet it presses (force-weighted
centroid of the triangles it touches, measured across the task's ideal fold line) and where the
sharpest bend lies within one mesh spacing along the line from it. The report gives the
pressing time by the paper's distance from press to bend (within one mesh spacing, where the
crease rule can act, and farther bands; the nail's first hold by the pinch lies far from the
line by design), also per phase of the running behaviour with the edges each phase creased
and how long the nail pressed the table (the finger stop under its surface) instead of paper;
when edges creased and the creased edges' set and final fold angles; the sheet's shape as each
phase ends (heights of the part that stays and of the flap, and how far the brought point
lies from its target) and once more a second after the episode, the sheet left alone; the
run's failure reason; and ground truth's verdict and fold metrics. ``--trace TEXT`` logs, every
10 ms of the phases whose name holds TEXT, the nail's and pins' heights and contact forces and
the sheet's fastest-rising vertex.

    python bench/fold_presses.py valley-fold --seed 1

A task file works as well, so a variant of a primitive's parameters can be measured by writing
it in YAML. ``--memory PATH`` pickles what the behaviours remember at the end (the corner
tracker with the frames the success check judged), to study the judge on them, with the sheet's
final state by ground truth under ``"sheet_truth"`` (its mesh, vertices, and creased edges with
their set angles). ``--snapshot TEXT DIR`` saves the world as the first phase whose name holds
TEXT begins (``model.mjb``, the simulation state in ``state.npy`` and the sheet's vertices and
rest points in ``sheet.npz``), so that what happens next can be replayed without the robot
(``bench/sheet_settle.py``).

``--mesh grid`` is a diagnosis, never a result: it swaps the world's lattice for 10 mm squares
split along the B-D diagonal (`bench/fold_flatness.py`), so that every line parallel to a C-A
fold lies on mesh edges and the fold can press flat; what still fails then is the primitives'
doing, not the mesh's (15 cm square sheets only).
"""

from __future__ import annotations

import argparse
import json
import pickle
from contextlib import nullcontext
from itertools import pairwise
from pathlib import Path
from unittest import mock

import paperhand  # noqa: F401  (sets MUJOCO_GL before MuJoCo loads)

# isort: split
import mujoco
import numpy as np
import py_trees
from fold_flatness import SIDE_M, grid

from paperhand.behaviours.context import RunContext
from paperhand.robots import dual_arm
from paperhand.robots.interface_only import InterfaceOnly
from paperhand.session import load, truth_success
from paperhand.tasks.compiler import compile_task
from paperhand.tasks.runner import _failure_reason
from paperhand.world import origami
from paperhand.world.catalog import worlds
from paperhand.world.sheet_mesh import SheetMesh

BANDS_MM = (0.0, 10.0, 30.0, 60.0, np.inf)
"""Press-to-bend distance bands of the report (mm of flat paper; the first is one mesh spacing
at the default 10 mm lattice)."""


def _press(world, nail: int) -> tuple[float, np.ndarray | None]:
    """The nail's normal force on the sheet's triangles and where it presses them (rest frame,
    m: the force-weighted centroid of the triangles it touches)."""
    crease = world.crease
    presses = crease.finger_presses(world.data, np.array([nail]))
    force = float(presses.sum())
    if force <= 0:
        return force, None
    centres = world.rest_points[crease.elements][:, :, :2].mean(axis=1)
    return force, presses @ centres / force


def _on_table(world, nail: int, stop: int, buffer: np.ndarray) -> float:
    """The nail's normal force on the finger stop under the table's surface (N): it presses the
    table, not paper."""
    data, force = world.data, 0.0
    for i in range(data.ncon):
        if {int(data.contact.geom[i][0]), int(data.contact.geom[i][1])} == {nail, stop}:
            mujoco.mj_contactForce(world.model, data, i, buffer)
            force += float(buffer[0])
    return force


TRACE_EVERY_S = 0.01
TRACED_TIPS = ("m1", "g1", "g2")


def _tips(world) -> dict[str, list[float]]:
    """Ground truth of the nail and the pins: centre height (mm) and contact force on the
    tip (N, z); how many pinch equalities are on; and the sheet's fastest-rising vertex (rest
    xy mm, height mm, speed mm/s)."""
    out: dict[str, list[float]] = {}
    for tip in TRACED_TIPS:
        z = world._robot.fingertip_pose(tip).position[2]
        out[tip] = [round(float(z) * 1000, 2), round(float(world._robot.contact_force(tip)[2]), 2)]
    out["pinch_equalities_on"] = [int(world.data.eq_active.sum())]
    velocity = _vertex_velocity_z(world)
    k = int(np.argmax(velocity))
    out["rising"] = [*(world.rest_points[k, :2] * 1000).round(1).tolist(),
                     round(float(world._vertices()[k, 2]) * 1000, 2),
                     round(float(velocity[k]) * 1000, 1)]
    return out


def _vertex_velocity_z(world) -> np.ndarray:
    """Vertical speed of every sheet vertex (m/s): each is a body with a slide joint triple."""
    m, d = world.model, world.data
    start = m.flex_vertadr[world.flex_id]
    bodies = m.flex_vertbodyid[start : start + m.flex_vertnum[world.flex_id]]
    dofs = m.body_dofadr[bodies]
    return np.where(dofs >= 0, d.qvel[np.maximum(dofs, 0) + 2], 0.0)


SETTLE_S = 1.0
"""After the episode the sheet is left alone this long, to see whether it was still moving."""


def _shape(world, line) -> dict[str, list[float]]:
    """Ground truth of the sheet's shape now: heights (mm; 10th, 50th, 90th percentile) of
    the part that stays and of the flap, and the bring point's gap to the onto point (mm, in
    the plane and in 3D)."""
    z = world._vertices()[:, 2] * 1000.0
    side = line.side(world.rest_points)
    bring, onto = world.params.fold
    gap = world.point_position(bring) - world.point_position(onto)
    return {
        "fixed_z_mm": np.percentile(z[side < 0], [10, 50, 90]).round(1).tolist(),
        "flap_z_mm": np.percentile(z[side > 0], [10, 50, 90]).round(1).tolist(),
        "gap_mm": [round(float(np.linalg.norm(gap[:2])) * 1000, 1),
                   round(float(np.linalg.norm(gap)) * 1000, 1)],
    }


def _save_snapshot(world, folder: Path) -> None:
    """The world now: its compiled model (with the creases' set coefficients), the whole
    simulation state and which bodies are the sheet's vertices."""
    folder.mkdir(parents=True, exist_ok=True)
    mujoco.mj_saveModel(world.model, str(folder / "model.mjb"), None)
    spec = mujoco.mjtState.mjSTATE_INTEGRATION
    state = np.zeros(mujoco.mj_stateSize(world.model, spec))
    mujoco.mj_getState(world.model, world.data, state, spec)
    np.save(folder / "state.npy", state)
    m = world.model
    start = m.flex_vertadr[world.flex_id]
    np.savez(folder / "sheet.npz", rest=world.rest_points, flex_id=world.flex_id,
             bodies=m.flex_vertbodyid[start : start + m.flex_vertnum[world.flex_id]],
             creased=np.array(world.crease.creased_edges(), dtype=int), edges=world.crease.edges,
             time_s=world.data.time)


def _grid_mesh(size_m: tuple[float, float], spacing_m: float) -> SheetMesh:
    if size_m != (SIDE_M, SIDE_M):
        raise SystemExit(f"--mesh grid needs a {SIDE_M * 1000:g} mm square sheet")
    return grid(round(SIDE_M / spacing_m))


def run(
    task: str, seed: int, every_s: float, min_force_n: float, sim_s: float | None = None,
    memory_out: Path | None = None, mesh: str = "lattice", trace: str | None = None,
    snapshot: tuple[str, Path] | None = None,
) -> dict[str, object]:
    graph = load(task, {})
    swap = mock.patch.object(origami, "lattice", _grid_mesh) if mesh == "grid" else nullcontext()
    with swap:
        world = worlds()[graph.world].build(graph.world_params, graph.sheet, seed)
    tree = compile_task(graph)
    robot = world.robot
    context = RunContext(robot=InterfaceOnly(robot), sheet=graph.sheet,
                         rng=np.random.default_rng(seed))
    tree.setup(context=context)
    nail = world.model.geom(dual_arm.tip_geom("m1")).id
    stop, buffer = world.model.geom("finger_stop").id, np.zeros(6)
    line = world._fold_line()
    along_unit = np.array([-line.normal[1], line.normal[0]])
    spacing = world.params.mesh_spacing_mm / 1000.0
    gaps, creased, next_sample = [], [], 0.0
    phases: dict[str, dict[str, float]] = {}
    shapes: dict[str, dict[str, list[float]]] = {}
    traced: list[dict[str, object]] = []
    next_trace = 0.0
    crease = None
    while robot.time_s < min(graph.timeout_s, sim_s or graph.timeout_s):
        tree.tick()
        if tree.root.status != py_trees.common.Status.RUNNING:
            break
        robot.advance()
        if world.crease is not crease:  # a new one where the world refined its mesh
            crease = world.crease
            middles = world.rest_points[crease.edges[crease.interior]][:, :, :2].mean(axis=1)
            across_edges = (middles - line.mid) @ line.normal
            along_edges = (middles - line.mid) @ along_unit
        tip = tree.tip()
        phase_name = f"{tip.name}: {tip.feedback_message}" if tip else ""
        phase = phases.setdefault(phase_name,
                                  {"press_s": 0.0, "near_bend_s": 0.0, "on_table_s": 0.0,
                                   "creased": 0})
        shapes[phase_name] = _shape(world, line)
        if snapshot and snapshot[0] in phase_name:
            _save_snapshot(world, snapshot[1])
            snapshot = None
        if trace and trace in phase_name and robot.time_s >= next_trace:
            next_trace = robot.time_s + TRACE_EVERY_S
            traced.append({"t": round(robot.time_s, 3), "phase": phase_name[-30:],
                           **_shape(world, line), **_tips(world)})
        newly = len(crease.state.creased_at) - (creased[-1][1] if creased else 0)
        newly = max(newly, 0)
        if newly:
            phase["creased"] += newly
            creased.append((round(robot.time_s, 2), len(crease.state.creased_at)))
        if robot.time_s < next_sample:
            continue
        next_sample = robot.time_s + every_s
        force, at = _press(world, nail)
        if force < min_force_n and _on_table(world, nail, stop, buffer) >= min_force_n:
            phase["on_table_s"] += every_s
        if at is None or force < min_force_n:
            continue
        angles = crease.fold_angles_deg(world.data)
        band = np.abs(along_edges - (at - line.mid) @ along_unit) < spacing
        if not band.any():
            continue
        sharpest = np.flatnonzero(band)[np.argmax(angles[band])]
        gaps.append(abs(float((at - line.mid) @ line.normal - across_edges[sharpest])))
        phase["press_s"] += every_s
        phase["near_bend_s"] += every_s * (gaps[-1] < BANDS_MM[1] / 1000.0)
    metrics = {"success": truth_success(world, graph.success), **world.metrics()}
    end_s = robot.time_s
    while robot.time_s < end_s + SETTLE_S:
        robot.advance()
    shapes[f"{SETTLE_S:g} s after the end, untouched"] = _shape(world, line)
    crease = world.crease
    final_deg = np.zeros(len(crease.edges))
    final_deg[crease.interior] = crease.fold_angles_deg(world.data)
    set_deg = np.array(list(crease.state.set_deg.values()))
    now_deg = final_deg[list(crease.state.set_deg)]
    if memory_out is not None:
        sheet_state = {"rest": world.rest_points, "triangles": world.mesh.triangles,
                       "vertices": world._vertices().copy(), "edges": crease.edges,
                       "set_deg": dict(crease.state.set_deg),
                       "creased_at": dict(crease.state.creased_at)}
        memory_out.write_bytes(pickle.dumps({**context.memory, "sheet_truth": sheet_state}))
    world.close()
    gaps_mm = np.array(gaps) * 1000.0
    return {
        "task": task, "seed": seed, "status": tree.root.status.value,
        "reason": _failure_reason(tree) if tree.root.status == py_trees.common.Status.FAILURE
        else "",
        "sim_s": round(robot.time_s, 2),
        "press_s": round(len(gaps) * every_s, 2),
        "press_s_by_distance_to_bend_mm": {
            f"{low:g}-{high:g}": round(float(np.sum((gaps_mm >= low) & (gaps_mm < high)))
                                       * every_s, 2)
            for low, high in pairwise(BANDS_MM)
        },
        "creased_edges_over_time": creased,
        "creased_set_deg_quartiles": np.percentile(set_deg, [0, 25, 50, 75, 100]).round(1).tolist()
        if set_deg.size else [],
        "creased_final_deg_quartiles": np.percentile(now_deg, [0, 25, 50, 75, 100]).round(1).tolist()
        if now_deg.size else [],
        "by_phase": {name: {k: round(v, 2) for k, v in found.items()}
                     for name, found in phases.items()
                     if found["press_s"] or found["creased"] or found["on_table_s"]},
        "shape_at_phase_end": shapes,
        **({"trace": traced} if trace else {}),
        **{k: metrics[k] for k in ("success", "corner_error_mm", "corner_error_3d_mm", "creased_edges",
                                    "crease_span_fraction", "sheet_drift_mm", "mesh_refined",
                                    "mesh_refine_waits", "pinch_events")},
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("task", nargs="?", default="valley-fold")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--every-s", type=float, default=0.02)
    parser.add_argument("--min-force-n", type=float, default=0.5)
    parser.add_argument("--sim-s", type=float, help="stop after this much simulated time")
    parser.add_argument("--memory", type=Path, help="pickle what the behaviours remember at "
                        "the end (the corner tracker and its frames) here")
    parser.add_argument("--trace", help="every 10 ms of the phases whose name holds this, "
                        "log the nail's and pins' heights and forces and the sheet's shape")
    parser.add_argument("--mesh", choices=("lattice", "grid"), default="lattice",
                        help="grid: a diagnosis on a mesh with lines along the fold (docstring)")
    parser.add_argument("--snapshot", nargs=2, metavar=("TEXT", "DIR"),
                        help="save the world as the first phase whose name holds TEXT begins")
    args = parser.parse_args()
    print(json.dumps(run(args.task, args.seed, args.every_s, args.min_force_n, args.sim_s,
                         args.memory, args.mesh, args.trace,
                         (args.snapshot[0], Path(args.snapshot[1])) if args.snapshot else None)))


if __name__ == "__main__":
    main()
