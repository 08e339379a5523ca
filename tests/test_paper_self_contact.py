"""The sheet's vertex spheres (``self_contact="vertices"``): one on every vertex, massless and
out of the camera's view, meeting the sheet's own triangles and nothing else."""

import mujoco
import numpy as np

from paperhand.sheet import SheetSpec
from paperhand.world.paper_sheet import PaperMaterial, compile_model, sheet_assets, sheet_body
from paperhand.world.sheet_mesh import lattice

SIDE_M = 0.05
MESH = lattice((SIDE_M, SIDE_M), 0.01)


def _model(self_contact: str) -> mujoco.MjModel:
    material = PaperMaterial(self_contact=self_contact)
    sheet = SheetSpec.square(SIDE_M * 1000)
    xml = f"""<mujoco><option timestep="0.001" integrator="discrete" solver="Newton"/>
      <asset>{sheet_assets(sheet)}</asset><worldbody>
      <geom name="table" type="plane" size="0.2 0.2 0.01"/>
      <body name="finger" pos="0.02 0.02 0.0064"><joint type="slide" axis="0 0 1"/>
        <geom name="tip" type="sphere" size="0.006" mass="0.1"/></body>
      {sheet_body(sheet, np.array([0.0, 0.0, 0.0002]), 0.0, MESH, material)}
      </worldbody></mujoco>"""
    return compile_model(xml, material)


def test_every_vertex_gets_one_massless_hidden_sphere_of_the_paper_radius():
    on_vertices, on_triangles = _model("vertices"), _model("triangles")
    bodies = on_vertices.flex_vertbodyid
    spheres = np.flatnonzero(np.isin(on_vertices.geom_bodyid, bodies))
    assert len(spheres) == len(MESH.points) == on_vertices.ngeom - on_triangles.ngeom
    assert np.all(on_vertices.geom_type[spheres] == mujoco.mjtGeom.mjGEOM_SPHERE)
    assert np.allclose(on_vertices.geom_size[spheres, 0], PaperMaterial().radius_m)
    assert np.allclose(on_vertices.body_mass[bodies], on_triangles.body_mass[bodies])
    assert np.all(on_vertices.geom_group[spheres] >= 3), "the camera draws groups 0-2 only"
    assert on_vertices.flex_selfcollide[0] == 0 and on_triangles.flex_selfcollide[0] != 0


def test_the_spheres_touch_the_sheet_only():
    """Lying flat under a resting fingertip, the sheet makes contacts with the table and the
    finger; its vertex spheres make none (no other triangle of a flat sheet is that near)."""
    model = _model("vertices")
    data = mujoco.MjData(model)
    for _ in range(200):
        mujoco.mj_step(model, data)
    spheres = set(np.flatnonzero(np.isin(model.geom_bodyid, model.flex_vertbodyid)))
    touching = {int(g) for c in data.contact[: data.ncon] for g in c.geom if g >= 0}
    assert touching >= {model.geom("table").id, model.geom("tip").id}
    assert not touching & spheres
