"""Carrying a running simulation over onto a sheet with a finer mesh.

The world refines its sheet once (:mod:`paperhand.world.origami`): a new model is compiled
with the same robot, table and camera and the sheet on a new mesh
(:func:`paperhand.world.row_mesh.rows_along`), and the physics state carries over:

| state | carried over as |
|---|---|
| time, controls, activations, mocap, active equalities | copied |
| robot joints (before the sheet's in ``qpos``/``qvel``) | copied, with the warm start |
| equality parameters (the pinch's anchors) | copied |
| each new sheet vertex's position and velocity | interpolated (barycentric) |

A new vertex is interpolated in the old mesh's triangle that holds its flat-sheet point.

Every new vertex therefore starts on the old sheet's surface, moving with it: the paper's
shape and motion are kept, only its discretisation changes. A new vertex lies on a chord of
the old surface where the old mesh was bent within a triangle's width, so it may start up to
about the sagitta of that bend (a fraction of a millimetre) off the old surface.
"""

from __future__ import annotations

import mujoco
import numpy as np

from paperhand.world.sheet_mesh import SheetMesh


def vertex_states(
    model: mujoco.MjModel, data: mujoco.MjData, flex_id: int
) -> tuple[np.ndarray, np.ndarray]:
    """Positions and velocities (world frame) of a flex's vertices, from their slide joints."""
    start, count = model.flex_vertadr[flex_id], model.flex_vertnum[flex_id]
    positions = data.flexvert_xpos[start : start + count].copy()
    velocities = np.zeros_like(positions)
    for i, body in enumerate(model.flex_vertbodyid[start : start + count]):
        joint = model.body_jntadr[body]
        dof = model.jnt_dofadr[joint]
        velocities[i] = data.xaxis[joint : joint + 3].T @ data.qvel[dof : dof + 3]
    return positions, velocities


def first_flex_joint(model: mujoco.MjModel, flex_id: int) -> int:
    """Index of the first joint of a flex's vertices: every joint before it is the robot's or
    another body's, and keeps its address when the sheet's mesh changes."""
    start, count = model.flex_vertadr[flex_id], model.flex_vertnum[flex_id]
    return int(model.body_jntadr[model.flex_vertbodyid[start : start + count]].min())


def interpolation(old_mesh: SheetMesh, points_xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For each flat-sheet point, the old mesh's triangle that holds it: its vertex indices and
    the point's barycentric weights (both points × 3)."""
    located = [old_mesh.locate(p) for p in points_xy]
    return np.array([ids for ids, _ in located]), np.array([w for _, w in located])


def carry_over(
    old: tuple[mujoco.MjModel, mujoco.MjData, int, SheetMesh],
    new: tuple[mujoco.MjModel, mujoco.MjData, int, SheetMesh],
) -> tuple[np.ndarray, np.ndarray]:
    """Write the state of ``old`` (model, data, flex id, mesh) into ``new``'s data; returns
    the :func:`interpolation` it used, to carry other per-vertex values over the same way."""
    old_model, old_data, old_flex, old_mesh = old
    model, data, flex, mesh = new
    kept = first_flex_joint(old_model, old_flex)
    if kept != first_flex_joint(model, flex) or any(
        old_model.joint(j).name != model.joint(j).name for j in range(kept)
    ):
        raise ValueError("the two models differ before the sheet's joints")
    nq, nv = old_model.jnt_qposadr[kept], old_model.jnt_dofadr[kept]
    data.time = old_data.time
    data.qpos[:nq], data.qvel[:nv] = old_data.qpos[:nq], old_data.qvel[:nv]
    data.qacc_warmstart[:nv] = old_data.qacc_warmstart[:nv]
    data.ctrl[:], data.act[:] = old_data.ctrl, old_data.act
    data.mocap_pos[:], data.mocap_quat[:] = old_data.mocap_pos, old_data.mocap_quat
    data.eq_active[:] = old_data.eq_active
    model.eq_data[:] = old_model.eq_data
    positions, velocities = vertex_states(old_model, old_data, old_flex)
    ids, weights = interpolation(old_mesh, mesh.points[:, :2])
    mujoco.mj_kinematics(model, data)
    start, count = model.flex_vertadr[flex], model.flex_vertnum[flex]
    for i, body in enumerate(model.flex_vertbodyid[start : start + count]):
        joint = model.body_jntadr[body]
        axes = data.xaxis[joint : joint + 3]
        q, dof = model.jnt_qposadr[joint], model.jnt_dofadr[joint]
        rest = data.xpos[body] - axes.T @ data.qpos[q : q + 3]
        data.qpos[q : q + 3] = axes @ (weights[i] @ positions[ids[i]] - rest)
        data.qvel[dof : dof + 3] = axes @ (weights[i] @ velocities[ids[i]])
    mujoco.mj_forward(model, data)
    return ids, weights
