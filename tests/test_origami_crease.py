"""The crease rule: a sharp bend under a pressing finger creases those edges, and only then."""

import mujoco
import numpy as np
import pytest

from paperhand.robots import dual_arm
from paperhand.sheet import SheetSpec
from paperhand.world.crease import CreaseModel, CreaseRule
from paperhand.world.crease_set import fold_angle_deg, set_coefficients
from paperhand.world.paper_sheet import PaperMaterial, compile_model, sheet_assets, sheet_body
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
PAPER = PaperMaterial()
BAR = f'type="capsule" size="0.006 {SIDE_M / 2 + 0.005}" euler="0 90 0"'


def _scene(
    finger_z: float, mass_kg: float, from_fold_m: float = 0.003, bar: bool = False,
    material: PaperMaterial = PAPER,
) -> tuple[mujoco.MjModel, mujoco.MjData, CreaseModel]:
    """The origami world's contacts (stiff, elliptic): with MuJoCo's defaults the finger pushes
    the sheet through the table instead of pressing it. The finger is a fingertip's sphere, or
    a bar as long as the fold line."""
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
        <geom name="tip" {BAR if bar else 'type="sphere" size="0.006"'} mass="{mass_kg}" contype="2" conaffinity="2"
          priority="2" {stiff}/></body>
      {sheet_body(sheet, np.array([0.0, 0.0, 0.0002]), 0.0, MESH, material)}
      </worldbody></mujoco>"""
    model = compile_model(xml, material)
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
        assert min(crease.state.set_deg[e] for e in creased & _midline_edges(crease)) > 150, (
            "a crease is set to the angle it was pressed to: on the fold line, folded flat")
    else:
        assert not creased


@pytest.mark.parametrize("edge_share, beside_the_fold", [(1 / 3, True), (1.0, False)])
def test_on_a_mesh_along_the_fold_only_its_row_creases(edge_share, beside_the_fold):
    """The fold lies on a row of edges, as on the mesh the world refines along a crease. A
    rule that lets an edge share the bend with its neighbours (a third, as where the fold
    crosses a lattice) also creases an edge beside the row that the press bends; one that asks
    the edge to carry the bend itself creases the row alone."""
    model, data, crease = _scene(0.0066, PRESS_KG)
    crease.rule = CreaseRule(period_steps=1, edge_share=edge_share)
    _fold_in_half(data)
    for _ in range(150):
        mujoco.mj_step(model, data)
        crease.after_step(data)
    creased = set(crease.creased_edges())
    assert creased & _midline_edges(crease)
    assert bool(creased - _midline_edges(crease)) == beside_the_fold


def _press_and_lift(model: mujoco.MjModel, data: mujoco.MjData, crease: CreaseModel,
                    *, free_hinge: bool) -> None:
    """Fold in half, crease the whole line under the bar, then take the bar away. With
    ``free_hinge`` the creased edges then lose their stiffness instead of keeping their set."""
    _fold_in_half(data)
    for _ in range(300):
        mujoco.mj_step(model, data)
        crease.after_step(data)
    assert set(crease.creased_edges()) >= _midline_edges(crease)
    if free_hinge:
        crease.bending()[crease.creased_edges()] = 0.0
    tip = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "tip")
    model.geom_contype[tip] = model.geom_conaffinity[tip] = 0


BOUNCES = pytest.mark.xfail(strict=True, reason="known limitation (docs/origami.md): on "
                            "MuJoCo's triangle-against-triangle self-contact a creased flap "
                            "left alone bounces on the layer under it")


@pytest.mark.parametrize("self_contact", ["vertices",
                                          pytest.param("triangles", marks=BOUNCES)])
@pytest.mark.parametrize("press_kg, from_fold_m", [(0.6, 0.003), (0.9, 0.0), (0.9, 0.003)])
def test_a_creased_fold_left_alone_lies_still(press_kg, from_fold_m, self_contact):
    """Creased under a bar pressing with 6-9 N, then left alone, the folded sheet comes to rest
    on itself: on a sphere on each vertex against the triangles it does within half a second;
    on MuJoCo's triangle-against-triangle contacts the flap keeps bouncing at up to
    0.75 m/s."""
    model, data, crease = _scene(0.0066, press_kg, from_fold_m, bar=True,
                                 material=PaperMaterial(self_contact=self_contact))
    _fold_in_half(data)
    for _ in range(300):
        mujoco.mj_step(model, data)
        crease.after_step(data)
    assert crease.creased_edges()
    tip = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "tip")
    model.geom_contype[tip] = model.geom_conaffinity[tip] = 0
    rising = model.body_dofadr[model.flex_vertbodyid] + 2
    fastest = 0.0
    for step in range(3000):
        mujoco.mj_step(model, data)
        if step >= 1000:
            fastest = max(fastest, float(np.abs(data.qvel[rising]).max()))
    assert fastest < 0.002, f"a vertex moved at {fastest * 1000:.1f} mm/s, 1-3 s after release"


@pytest.mark.parametrize("free_hinge", [False, True])
def test_a_crease_keeps_its_set_against_a_lift(free_hinge):
    """A probe lifts the middle of the flap's free edge with 1.2 times the flap's weight (the
    whole sheet weighs twice the flap). Paper keeps the set of its crease, so the flap opens by
    several degrees; a crease that only lost its stiffness (a free hinge) lets it swing open."""
    model, data, crease = _scene(0.0066, 3 * PRESS_KG, bar=True)
    _press_and_lift(model, data, crease, free_hinge=free_hinge)
    rest = MESH.points
    far_edge = np.flatnonzero(np.isclose(rest[:, 1], rest[:, 1].max()))
    probe = far_edge[np.argmin(np.abs(rest[far_edge, 0] - SIDE_M / 2))]
    flap_n = 0.08 * SIDE_M * (SIDE_M / 2) * 9.81
    data.xfrc_applied[model.flex_vertbodyid[probe], 2] = 1.2 * flap_n
    for _ in range(1000):
        mujoco.mj_step(model, data)
    lifted_mm = 1000 * data.flexvert_xpos[probe, 2]
    if free_hinge:
        assert lifted_mm > 25
    else:
        assert lifted_mm < 8, "the set holds the flap within about ten degrees of folded flat"


@pytest.mark.parametrize("set_deg", [40.0, 100.0, 150.0, 179.0])
def test_a_set_is_the_least_bending_energy_at_its_angle(set_deg):
    """MuJoCo's own bending force on an edge whose coefficients are set at ``set_deg``: none at
    that angle, and about it the torque the flat sheet's coefficients give about flat."""
    model, data, crease = _scene(0.05, PRESS_KG)
    mujoco.mj_forward(model, data)
    edge = int(crease.interior[len(crease.interior) // 2])
    corners = [*crease.edges[edge], *crease.flaps[edge]]
    flat = crease.flat_bending[edge].copy()
    model.flex_bending[:] = 0.0
    model.flex_stiffness[:] = 0.0
    rest = data.flexvert_xpos[corners].copy()
    far = model.flex_vertbodyid[corners[3]]
    slide = model.jnt_qposadr[model.body_jntadr[far]]
    axis = (rest[1] - rest[0]) / np.linalg.norm(rest[1] - rest[0])
    along = rest[0] + axis * ((rest[3] - rest[0]) @ axis)
    offset = rest[3] - along

    def place(angle_deg: float) -> np.ndarray:
        """Turn the far flap to this fold angle; returns the four corners."""
        phi = np.radians(angle_deg)
        turned = along + offset * np.cos(phi) + np.cross(axis, offset) * np.sin(phi)
        data.qpos[slide : slide + 3] = turned - rest[3]
        mujoco.mj_forward(model, data)
        return data.flexvert_xpos[corners].copy()

    def torque(angle_deg: float) -> float:
        """Bending force on the far vertex along its path of increasing fold angle."""
        direction = place(angle_deg + 0.01) - place(angle_deg)
        place(angle_deg)
        force = data.qfrc_spring[model.body_dofadr[far] :][:3]
        return float(force @ direction[3] / np.linalg.norm(direction[3]))

    crease.bending()[edge] = flat
    push_from_flat = torque(10.0)
    assert push_from_flat < 0
    at_set = place(set_deg)
    assert fold_angle_deg(at_set) == pytest.approx(set_deg, abs=1e-4)
    crease.bending()[edge] = set_coefficients(flat, at_set)
    assert abs(torque(set_deg)) < 1e-6 * abs(push_from_flat)
    assert torque(set_deg - 10) == pytest.approx(-push_from_flat, rel=0.01)
    if set_deg + 10 < 180:
        assert torque(set_deg + 10) == pytest.approx(push_from_flat, rel=0.01)
