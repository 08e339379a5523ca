"""A sheet of printer paper as a MuJoCo flex shell, with its coloured corner markers.

The mesh is the lattice of :mod:`paperhand.world.sheet_mesh`, the same for every task, so no
fold hinges on a line that was built into it. Marker squares are painted into the sheet's
texture, so the camera sees them on both faces wherever the paper is.

The sheet meets itself by MuJoCo's triangle-against-triangle self-collision, or (material
``self_contact="vertices"``) through a sphere of its collision radius on every vertex against
its triangles (:func:`compile_model`). MuJoCo's gives one contact per pair of triangles, at a
point that two faces lying on each other do not define, and a creased flap left alone on the
layer under it keeps bouncing on them at up to 0.75 m/s; on the vertex spheres it lies still
(``tests/test_origami_crease.py``), though nothing then stops an edge passing an edge between
vertices. A vertex against a face is the contact cloth simulators build on, beside edge
against edge (Bridson, Fedkiw and Anderson, "Robust treatment of collisions, contact and
friction for cloth animation", SIGGRAPH 2002).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Literal

import mujoco
import numpy as np

from paperhand.palette import RGB
from paperhand.sheet import MARKER_SIDE_MM, SheetSpec
from paperhand.world.sheet_mesh import SheetMesh

SHEET_NAME = "paper"
VERTEX_CONTYPE = 4
"""The collision bit of the vertex spheres: they meet the sheet's triangles and nothing else."""
TEXTURE_PX_PER_MM = 2
CONTACT_SOLIMP = "0.9999 0.99999 0.001"
"""Paper's contacts, as hard as MuJoCo resolves them."""


@dataclass(frozen=True)
class PaperMaterial:
    """Printer paper: about 80 g/m², E ≈ 4 GPa, 0.1 mm, Poisson 0.3."""

    grammage_g_m2: float = 80.0
    young_pa: float = 4.0e9
    poisson: float = 0.3
    thickness_m: float = 1.0e-4
    damping: float = 2.0e-5
    radius_m: float = 2.0e-4
    friction: float = 0.5
    self_contact: Literal["vertices", "triangles"] = "triangles"
    """How the sheet meets itself: a sphere on each vertex against its triangles, or MuJoCo's
    triangle-against-triangle self-collision (module docstring)."""
    solref: str = "0.002 1"
    """Paper on paper as stiff as every other paper contact of the world: at MuJoCo's default
    (0.02 s) a 3 N press pushes an upper layer through the lower one."""



def marker_squares(sheet: SheetSpec, side_mm: float = MARKER_SIDE_MM) -> dict[str, tuple[float, ...]]:
    """Point name -> (x0, y0, x1, y1) mm of its marker square, inside the sheet."""
    w, h = sheet.size_mm
    squares = {}
    for point in sheet.markers:
        x, y = sheet.points[point]
        x0 = min(max(x - side_mm / 2, 0.0), w - side_mm)
        y0 = min(max(y - side_mm / 2, 0.0), h - side_mm)
        squares[point] = (x0, y0, x0 + side_mm, y0 + side_mm)
    return squares


def texture_image(sheet: SheetSpec) -> np.ndarray:
    """White paper with the marker squares; row 0 is the sheet's y = 0 edge."""
    w, h = (round(s * TEXTURE_PX_PER_MM) for s in sheet.size_mm)
    image = np.full((h, w, 3), 235, dtype=np.uint8)
    for point, (x0, y0, x1, y1) in marker_squares(sheet).items():
        colour = np.array(RGB[sheet.markers[point]]) * 255
        rows = slice(int(y0 * TEXTURE_PX_PER_MM), int(y1 * TEXTURE_PX_PER_MM))
        cols = slice(int(x0 * TEXTURE_PX_PER_MM), int(x1 * TEXTURE_PX_PER_MM))
        image[rows, cols] = colour.astype(np.uint8)
    return image


def sheet_assets(sheet: SheetSpec) -> str:
    """MJCF assets: a texture of the right size, painted by :func:`paint_markers` after compile."""
    h, w = texture_image(sheet).shape[:2]
    return (
        f'<texture name="paper_tex" type="2d" builtin="flat" width="{w}" height="{h}" '
        'rgb1="1 1 1"/><material name="paper_mat" texture="paper_tex"/>'
    )


def sheet_body(
    sheet: SheetSpec,
    origin: np.ndarray,
    yaw_rad: float,
    mesh: SheetMesh,
    material: PaperMaterial = PaperMaterial(),
) -> str:
    """MJCF of the flex: the sheet's A corner at ``origin`` (m), rotated by ``yaw_rad``."""
    size_m = (sheet.size_mm[0] / 1000.0, sheet.size_mm[1] / 1000.0)
    points, triangles = mesh.points, mesh.triangles
    uv = np.column_stack([points[:, 0] / size_m[0], points[:, 1] / size_m[1]])
    mass_kg = material.grammage_g_m2 * size_m[0] * size_m[1] / 1000.0
    xml_points = " ".join(f"{x:.6f} {y:.6f} {z:.6f}" for x, y, z in points)
    return f"""
      <flexcomp name="{SHEET_NAME}" type="direct" dim="2" radius="{material.radius_m}"
        mass="{mass_kg:.6f}" pos="{origin[0]:.6f} {origin[1]:.6f} {origin[2]:.6f}"
        quat="{np.cos(yaw_rad / 2):.8f} 0 0 {np.sin(yaw_rad / 2):.8f}" material="paper_mat"
        point="{xml_points}" element="{" ".join(map(str, triangles.ravel()))}"
        texcoord="{" ".join(f"{u:.6f}" for u in uv.ravel())}">
        <elasticity young="{material.young_pa}" poisson="{material.poisson}"
          thickness="{material.thickness_m}" elastic2d="both" damping="{material.damping}"/>
        <contact solimp="{CONTACT_SOLIMP}" solref="{material.solref}" friction="{material.friction}" condim="3"
          contype="3" conaffinity="{3 | VERTEX_CONTYPE}"
          selfcollide="{'none' if material.self_contact == 'vertices' else 'auto'}"/>
      </flexcomp>"""


def compile_model(xml: str, material: PaperMaterial = PaperMaterial()) -> mujoco.MjModel:
    """Compile a scene that holds one :func:`sheet_body` of ``material``, with a massless,
    invisible sphere of the paper's collision radius and contact on each of its vertices
    (unless the material's ``self_contact`` is MuJoCo's triangles)."""
    spec = mujoco.MjSpec.from_string(xml)
    if material.self_contact == "triangles":
        return spec.compile()
    vertex = re.compile(rf"{SHEET_NAME}_\d+")
    for body in spec.bodies:
        if not vertex.fullmatch(body.name):
            continue
        sphere = body.add_geom()
        sphere.type = mujoco.mjtGeom.mjGEOM_SPHERE
        sphere.size[0] = material.radius_m
        sphere.mass = 0.0
        sphere.group = 5
        sphere.contype, sphere.conaffinity = VERTEX_CONTYPE, 0
        sphere.condim = 3
        sphere.friction[0] = material.friction
        sphere.solref[:] = [float(v) for v in material.solref.split()]
        sphere.solimp[:3] = [float(v) for v in CONTACT_SOLIMP.split()]
    return spec.compile()


def paint_markers(model: mujoco.MjModel, sheet: SheetSpec) -> None:
    """Write the marker texture into the compiled model (rendering data only)."""
    tex = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_TEXTURE, "paper_tex")
    image = texture_image(sheet)
    start = model.tex_adr[tex]
    model.tex_data[start : start + image.size] = image.ravel()
