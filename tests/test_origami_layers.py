"""Layers of paper pressed by a fingertip keep their order and their spacing: no layer passes
through another, at 3 N and at 6 N, for a sheet folded once (two layers) and twice (three)."""

import mujoco
import numpy as np
import pytest

from paperhand.robots import dual_arm
from paperhand.sheet import SheetSpec
from paperhand.world.origami import OrigamiParams, build
from paperhand.world.paper_sheet import PaperMaterial, compile_model, sheet_assets, sheet_body
from paperhand.world.sheet_mesh import lattice

SIDE_M = 0.08
MATERIAL = PaperMaterial()
STIFF = f'solimp="{dual_arm.CONTACT_SOLIMP}" solref="{dual_arm.CONTACT_SOLREF}"'


def _folded_scene(
    layers: int, force_n: float, material: PaperMaterial = MATERIAL
) -> tuple[mujoco.MjModel, mujoco.MjData, np.ndarray]:
    """A sheet folded ``layers - 1`` times along rows of its mesh (a zigzag), layers 0.6 mm
    apart, and a fingertip resting on it with ``force_n`` of weight. Returns each vertex's
    layer."""
    params = OrigamiParams(fold=("C", "A"))
    sheet = SheetSpec.square(SIDE_M * 1000)
    mesh = lattice((SIDE_M, SIDE_M), params.mesh_spacing_mm / 1000.0)
    xml = f"""<mujoco><option timestep="{params.timestep_s}" integrator="discrete"
      solver="Newton" cone="elliptic" impratio="{params.impratio}"
      tolerance="{params.solver_tolerance}"><flag refsafe="disable"/></option>
      <asset>{sheet_assets(sheet)}</asset><worldbody>
      <geom name="table" type="plane" size="0.2 0.2 0.01" priority="1" {STIFF}/>
      <body name="finger" pos="{SIDE_M / 2} {SIDE_M / 6} 0.0075">
        <joint type="slide" axis="0 0 1"/>
        <geom type="sphere" size="{dual_arm.TIP_RADIUS_M}" mass="{force_n / 9.81}" priority="2"
          {STIFF}/></body>
      {sheet_body(sheet, np.array([0.0, 0.0, 0.0002]), 0.0, mesh, material)}
      </worldbody></mujoco>"""
    model = compile_model(xml, material)
    data = mujoco.MjData(model)
    rest = mesh.points
    rows = np.unique(rest[:, 1])
    panel = rows[(len(rows) - 1) // layers]
    layer = np.minimum((rest[:, 1] - 1e-9) // panel, layers - 1).astype(int).clip(0)
    local = rest[:, 1] - layer * panel
    folded = rest.copy()
    folded[:, 1] = np.where(layer % 2 == 0, local, panel - local)
    folded[:, 2] = layer * 0.0006
    data.qpos[1 : 1 + rest.size] = (folded - rest).ravel()  # test set-up: the folded start
    return model, data, layer


@pytest.mark.parametrize("self_contact", ["triangles", "vertices"])
@pytest.mark.parametrize("layers", [2, 3])
@pytest.mark.parametrize("force_n", [3.0, 6.0])
def test_pressed_layers_keep_their_order_and_spacing(layers, force_n, self_contact):
    model, data, layer = _folded_scene(layers, force_n, PaperMaterial(self_contact=self_contact))
    for _ in range(round(0.6 / model.opt.timestep)):
        mujoco.mj_step(model, data)
    x = data.flexvert_xpos
    pairs = 0
    for k in range(layers - 1):
        upper = np.flatnonzero(layer == k + 1)
        for i in np.flatnonzero(layer == k):
            apart = np.linalg.norm(x[upper, :2] - x[i, :2], axis=1)
            if apart.min() > 0.003:
                continue
            j = upper[np.argmin(apart)]
            gap = x[j, 2] - x[i, 2]
            pairs += 1
            assert gap > 1.5 * MATERIAL.radius_m, (
                f"layer {k + 1} {gap * 1000:.2f} mm above layer {k} at "
                f"{x[i, :2] * 1000} mm (two radii: {2 * MATERIAL.radius_m * 1000:.1f} mm)"
            )
    assert pairs >= 20 * (layers - 1)


def test_paper_contacts_are_as_stiff_as_declared():
    """MuJoCo softens any solref under two timesteps unless refsafe is off; a 2 ms step with
    refsafe on turned the 0.002 s contacts into 0.004 s ones and the fold failed. Every contact
    row's damping B = 2 / (dmax · timeconst) must show the declared 0.002 s."""
    world = build(OrigamiParams(fold=("C", "A")), SheetSpec.square(), seed=1)
    try:
        data = world.data
        mujoco.mj_forward(world.model, data)
        rows = data.efc_type[: data.nefc] == mujoco.mjtConstraint.mjCNSTR_CONTACT_ELLIPTIC
        assert rows.sum() > 100  # the sheet lies on the table
        dmax = 0.99999
        timeconst = 2.0 / (dmax * data.efc_KBIP[: data.nefc][rows, 1])
        assert np.allclose(timeconst, 0.002, rtol=0.01), np.unique(timeconst.round(5))
    finally:
        world.close()
