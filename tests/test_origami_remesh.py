"""Carrying a running simulation over onto a new mesh of its sheet."""

import mujoco
import numpy as np

from paperhand.sheet import SheetSpec
from paperhand.world.paper_sheet import compile_model, sheet_assets, sheet_body
from paperhand.world.remesh import carry_over, vertex_states
from paperhand.world.row_mesh import rows_along
from paperhand.world.sheet_mesh import lattice

SHEET = SheetSpec.square()


def _scene(mesh, yaw: float = 0.3) -> tuple[mujoco.MjModel, mujoco.MjData, int]:
    xml = f"""<mujoco><option timestep="0.001"/><asset>{sheet_assets(SHEET)}</asset>
    <worldbody><geom type="plane" size="0.4 0.4 0.01"/>
      <body name="finger" pos="0 0 0.05"><joint name="lift" type="slide" axis="0 0 1"/>
        <joint name="swing" type="hinge" axis="1 0 0"/>
        <geom type="sphere" size="0.01" mass="0.01"/></body>
      <body name="carrier" mocap="true" pos="0.1 0 0.01"/>
      {sheet_body(SHEET, np.array([0.02, -0.01, 0.0002]), yaw, mesh)}
    </worldbody>
    <equality><connect body1="paper_0" body2="carrier" anchor="0 0 0" active="false"/>
    </equality><actuator><position joint="lift" kp="10"/></actuator></mujoco>"""
    model = compile_model(xml)
    return model, mujoco.MjData(model), 0


def test_positions_velocities_and_the_rest_carry_over():
    old_mesh = lattice((0.15, 0.15), 0.01)
    old_model, old_data, flex = _scene(old_mesh)
    rng = np.random.default_rng(3)
    old_data.qpos[:] = rng.normal(0, 0.01, old_model.nq)
    old_data.qvel[:] = rng.normal(0, 0.1, old_model.nv)
    old_data.ctrl[:] = 0.02
    old_data.mocap_pos[0] = [0.05, 0.04, 0.03]
    old_data.eq_active[0] = 1
    old_model.eq_data[0, 3:6] = [0.001, 0.002, 0.003]
    old_data.time = 1.25
    mujoco.mj_forward(old_model, old_data)
    mesh = rows_along((0.15, 0.15), 0.01, np.array([0.075, 0.075]), np.array([1.0, -1.0]))
    model, data, _ = _scene(mesh)
    carry_over((old_model, old_data, flex, old_mesh), (model, data, flex, mesh))
    x_old, v_old = vertex_states(old_model, old_data, flex)
    x_new, v_new = vertex_states(model, data, flex)
    for i, p in enumerate(mesh.points[:, :2]):
        ids, weights = old_mesh.locate(p)
        np.testing.assert_allclose(x_new[i], weights @ x_old[ids], atol=1e-12)
        np.testing.assert_allclose(v_new[i], weights @ v_old[ids], atol=1e-12)
    assert data.time == 1.25
    np.testing.assert_array_equal(data.qpos[:2], old_data.qpos[:2])
    np.testing.assert_array_equal(data.qvel[:2], old_data.qvel[:2])
    np.testing.assert_array_equal(data.ctrl, old_data.ctrl)
    np.testing.assert_array_equal(data.mocap_pos, old_data.mocap_pos)
    assert data.eq_active[0] == 1
    np.testing.assert_array_equal(model.eq_data[0], old_model.eq_data[0])
