"""The crease rule: a sharp bend under a pressing finger creases those edges, and only then."""

import mujoco
import numpy as np
import pytest

from paperhand.robots import dual_arm
from paperhand.sheet import SheetSpec
from paperhand.world.crease import CreaseModel, CreaseRule
from paperhand.world.paper_sheet import sheet_assets, sheet_body
from paperhand.world.sheet_mesh import lattice

SIDE_M, SPACING_M = 0.08, 0.01
MESH = lattice((SIDE_M, SIDE_M), SPACING_M)
ROWS = np.unique(MESH.points[:, 1])
FOLD_Y = float(ROWS[len(ROWS) // 2])
"""The test folds the sheet along a row of its mesh, nearest its middle."""
PRESS_KG = 0.3
"""The finger presses with its weight, about 3 N; it touches only the paper, so that all of
its weight goes through the fold."""
LIGHT_KG = 0.03


def _scene(
    finger_z: float, mass_kg: float, from_fold_m: float = 0.003
) -> tuple[mujoco.MjModel, mujoco.MjData, CreaseModel]:
    """The origami world's contacts (stiff, elliptic): with MuJoCo's defaults the finger pushes
    the sheet through the table instead of pressing it."""
    gravcomp = 1 if finger_z > 0.02 else 0
    sheet = SheetSpec.square(SIDE_M * 1000)
    stiff = f'solimp="{dual_arm.CONTACT_SOLIMP}" solref="{dual_arm.CONTACT_SOLREF}"'
    xml = f"""<mujoco><option timestep="0.001" integrator="discrete" solver="Newton"
      cone="elliptic" impratio="10"/>
      <asset>{sheet_assets(sheet)}</asset><worldbody>
      <geom name="table" type="plane" size="0.2 0.2 0.01" priority="1" {stiff}/>
      <body name="finger" pos="{SIDE_M / 2} {FOLD_Y - from_fold_m} {finger_z}"
        gravcomp="{gravcomp}">
        <joint type="slide" axis="0 0 1"/>
        <geom name="tip" type="sphere" size="0.006" mass="{mass_kg}" contype="2" conaffinity="2"
          priority="2" {stiff}/></body>
      {sheet_body(sheet, np.array([0.0, 0.0, 0.0002]), 0.0, MESH)}
      </worldbody></mujoco>"""
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    tip = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "tip")
    return model, data, CreaseModel(model, 0, {tip}, CreaseRule(period_steps=1))


def _fold_in_half(data: mujoco.MjData) -> None:
    """Test set-up only: place the far part folded over the near one, 1 mm above it."""
    rest = MESH.points
    folded = rest.copy()
    far = rest[:, 1] > FOLD_Y + 1e-9
    folded[far, 1] = 2 * FOLD_Y - rest[far, 1]
    folded[far, 2] = 0.001
    data.qpos[1 : 1 + rest.size] = (folded - rest).ravel()


def _midline_edges(crease: CreaseModel) -> set[int]:
    on = np.abs(MESH.points[:, 1] - FOLD_Y) < 1e-9
    return {int(e) for e in crease.interior if on[crease.edges[e]].all()}


def _distance_from(edges: set[int], crease: CreaseModel, *, x: float | None = None,
                   y: float | None = None) -> np.ndarray:
    """Distance (m) of each edge's midpoint from the line x = ``x`` or y = ``y`` (rest)."""
    middle = MESH.points[crease.edges[sorted(edges)]].mean(axis=1)
    return np.abs(middle[:, 0] - x) if x is not None else np.abs(middle[:, 1] - y)


@pytest.mark.parametrize("finger_z, mass_kg, from_fold_m, expect_crease", [
    (0.0066, PRESS_KG, 0.003, True),   # pressed at about 3 N on the bend's triangles: creases
    (0.0066, LIGHT_KG, 0.003, False),  # touched at about 0.3 N: light handling does not crease
    (0.0066, PRESS_KG, 0.025, False),  # pressed, but two cells away from the bend
    (0.05, PRESS_KG, 0.003, False),    # nobody presses
])
def test_crease_needs_both_a_sharp_bend_and_a_press(finger_z, mass_kg, from_fold_m,
                                                    expect_crease):
    model, data, crease = _scene(finger_z, mass_kg, from_fold_m)
    _fold_in_half(data)
    for _ in range(150):
        mujoco.mj_step(model, data)
        crease.after_step(data)
    creased = set(crease.creased_edges())
    if expect_crease:
        assert creased & _midline_edges(crease), "the pressed part of the fold line creases"
        assert _distance_from(creased, crease, y=FOLD_Y).max() <= SPACING_M / 2, (
            "nothing creases beyond the band of edges that share the bend")
        first = crease.bend_start + min(creased) * crease.per_edge
        assert not model.flex_bending[first : first + crease.per_edge].any()
    else:
        assert not creased
