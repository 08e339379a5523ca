"""The origami table: the dual-arm robot, a sheet of paper that creases, an RGB-D camera.

Randomised per run (seeded): the sheet's position (±``position_jitter_mm``) and rotation
(±``rotation_jitter_deg``), paper and table friction, camera noise. Ground truth leaves the
world only through :meth:`OrigamiWorld.metrics`.
"""

from __future__ import annotations

from typing import Any, Literal

import mujoco
import numpy as np
from pydantic import Field

from paperhand.params import Params, PointName
from paperhand.robots import dual_arm
from paperhand.robots.interface import HandArm, RobotFault
from paperhand.robots.origami_robot import CameraSpec, DualArmRobot
from paperhand.sheet import SheetSpec
from paperhand.world.base import SimWorld, WorldParamError, WorldSpec, check_points, register_world
from paperhand.world.crease import CreaseModel, CreaseRule
from paperhand.world.crease_estimate import estimate_crease
from paperhand.world.fold_truth import FoldLine, LayerOrder, crease_report, fixed_part_drift_mm
from paperhand.world.paper_sheet import (
    SHEET_NAME,
    PaperMaterial,
    compile_model,
    paint_markers,
    sheet_assets,
    sheet_body,
)
from paperhand.world.pinch import PinchModel, PinchRule, pinch_equalities_xml
from paperhand.world.remesh import carry_over
from paperhand.world.row_mesh import rows_along
from paperhand.world.sheet_mesh import SheetMesh, lattice

TABLE_HALF_M = 0.35
LAYER_CHECK_STEPS = 10
"""Ground truth checks the layers' order every this many physics steps (10 ms)."""
REFINE_SPREAD_M = 0.002
"""The folded vertices' crease bisectors must agree within this for the mesh to be refined."""
CAMERA = "overhead"
TABLE_MATERIAL = '<material name="table" rgba="0.25 0.27 0.3 1" specular="0" shininess="0"/>'
"""A matte dark mat, as under a real origami robot: with MuJoCo's default specular the light
above the camera left a highlight on the table as bright as paper, and the camera saw the
sheet's outline reach into it."""


class OrigamiParams(Params):
    position_jitter_mm: float = Field(10.0, ge=0, le=30, description="sheet offset bound")
    rotation_jitter_deg: float = Field(5.0, ge=0, le=30, description="sheet rotation bound")
    paper_friction: tuple[float, float] = Field((0.45, 0.55), description="paper μ range")
    table_friction: tuple[float, float] = Field((0.35, 0.45), description="table μ range")
    rgb_noise: float = Field(2.0, ge=0, description="camera RGB noise σ (0-255)")
    depth_noise_mm: float = Field(0.5, ge=0, description="depth noise σ")
    force_noise_n: float = Field(
        1 / 160, ge=0, description="fingertip force sensor noise σ (N): the resolution of an "
        "ATI Nano17 (SI-25-0.25), a 17 mm 6-axis F/T sensor of fingertip size"
    )
    camera_size_px: tuple[int, int] = Field((400, 300), description="width, height")
    mesh_spacing_mm: float = Field(
        10.0, ge=4, le=25, description="vertex spacing of the sheet's lattice mesh"
    )
    timestep_s: float = Field(
        0.001, gt=0, le=0.001, description="physics and control period (at 2 ms pressed "
        "layers of paper pass through each other)"
    )
    solver_tolerance: float = Field(
        1e-8, gt=0, le=1e-3, description="Newton solver tolerance (1e-5 costs 0.85-0.98 as "
        "much, but a 6 N press then sinks one layer 0.12 mm into the other)"
    )
    solver_iterations: int = Field(
        100, ge=1, le=100, description="most Newton iterations a step may take"
    )
    refine_mesh: bool = Field(
        True, description="where the paper is first pressed while bent sharp, over a part "
        "folded onto the sheet, re-mesh the sheet with rows of edges along the crease that "
        "part implies (paper on a mesh bends tight only along its edges)"
    )
    impratio: float = Field(10.0, ge=1, le=100, description="friction-to-normal impedance "
                            "ratio (elliptic cones): higher lets less paper creep under a pin")
    finger_stop_mm: float = Field(
        1.0, ge=0, le=3, description="fingertips meet the table this far below its surface, so "
        "a finger pressing paper presses it onto the table instead of reaching past it"
    )
    crease_angle_deg: float = Field(
        90.0, gt=0, lt=180, description="crease rule: largest angle between the normals of the "
        "triangles around an edge (the edge itself bent over a third of it)"
    )
    crease_force_n: float = Field(
        1.0, gt=0, description="crease rule: finger force on the triangles around a bent edge"
    )
    crease_hold_s: float = Field(0.05, ge=0, le=1, description="crease rule: for this long")
    crease_row_share: float = Field(
        1.0, gt=0, le=1, description="crease rule on the refined mesh: the share of "
        "crease_angle_deg the edge itself must be bent (its rows run along the crease, so the "
        "bend lies on one row; on the lattice a zigzag of edges shares it, hence a third)"
    )
    self_contact: Literal["vertices", "triangles"] = Field(
        "triangles", description="how the sheet meets itself: MuJoCo's triangle-against-"
        "triangle self-collision (on which a creased flap left alone keeps bouncing on the "
        "layer under it), or a sphere on each vertex against its triangles (which lets the "
        "flap lie still, but not edge meet edge: docs/origami.md, Known limitations)"
    )
    fold: tuple[PointName, PointName] = Field(
        description="the point the evaluated fold brings and the point it brings it onto, e.g. "
        "[C, A]: ground truth reports their distance, the crease against their perpendicular "
        "bisector, and drift on the side of the onto point",
    )


class OrigamiWorld(SimWorld):
    def __init__(self, params: OrigamiParams, sheet: SheetSpec, seed: int) -> None:
        check_points(params, sheet.points)
        if params.fold[0] == params.fold[1]:
            raise WorldParamError(f"world parameter 'fold' names {params.fold[0]!r} twice; "
                                  "name the point folded and the point it lands on")
        self.params, self.sheet = params, sheet
        rng = np.random.default_rng(seed)
        jitter = params.position_jitter_mm / 1000.0
        self.offset = rng.uniform(-jitter, jitter, 2)
        self.yaw = np.radians(rng.uniform(-params.rotation_jitter_deg, params.rotation_jitter_deg))
        paper_mu = float(rng.uniform(*params.paper_friction))
        table_mu = float(rng.uniform(*params.table_friction))
        self.size_m = (sheet.size_mm[0] / 1000.0, sheet.size_mm[1] / 1000.0)
        rotation = _rot2(self.yaw)
        origin = np.r_[self.offset - rotation @ (np.array(self.size_m) / 2), 0.0002]
        self.sheet_to_world = np.block([[rotation, origin[:2, None]], [np.zeros((1, 2)), 1.0]])
        self._materials = (origin, paper_mu, table_mu)
        self._use_mesh(lattice(self.size_m, params.mesh_spacing_mm / 1000.0))
        self._compile()
        self.crease = self._crease_model()
        self.refined: dict[str, float] = {}
        self.refine_waits: list[tuple[float, str]] = []
        w, h = params.camera_size_px
        camera = CameraSpec(CAMERA, w, h, params.depth_noise_mm / 1000.0, params.rgb_noise)
        self._robot = DualArmRobot(
            self.model, self.data, [camera], np.random.default_rng(seed + 7919),
            after_step=self._after_step, grip=self._grip, force_noise_n=params.force_noise_n,
        )
        self.pinch = PinchModel(
            self.model,
            self.flex_id,
            {n: self.vert0 + v for n, v in self.corners.items()},
            {f: mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_GEOM, dual_arm.tip_geom(f))
             for f in ("m1", "m2")},
            PinchRule(),
        )
        for _ in range(200):
            mujoco.mj_step(self.model, self.data)
        self.start_positions = self._vertices().copy()
        self.layers = LayerOrder(self._fold_line(), self.rest_points, self.mesh.triangles,
                                 self._interior(), params.mesh_spacing_mm / 1000.0)
        self._steps = 0

    def _use_mesh(self, mesh: SheetMesh) -> None:
        self.mesh = mesh
        self.rest_points = mesh.points
        self.point_weights = {n: mesh.locate(self.sheet.point(n)) for n in self.sheet.points}
        self.corners = {
            n: int(np.argmin(np.linalg.norm(mesh.points[:, :2] - self.sheet.point(n), axis=1)))
            for n in self.sheet.points if _is_corner(self.sheet, n)
        }

    def _compile(self) -> None:
        """A model of the scene on the current mesh, fresh data for it, and the sheet's flex."""
        origin, paper_mu, table_mu = self._materials
        paper = PaperMaterial(friction=paper_mu, self_contact=self.params.self_contact)
        self.model = compile_model(_scene_xml(
            self.params, self.sheet, origin, self.yaw, paper, table_mu, self.corners, self.mesh,
        ), paper)
        self.model.vis.quality.offsamples = 0
        paint_markers(self.model, self.sheet)
        self.data = mujoco.MjData(self.model)
        self.flex_id = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_FLEX, SHEET_NAME)
        self.vert0 = int(self.model.flex_vertadr[self.flex_id])

    def _crease_model(self, edge_share: float = CreaseRule.edge_share) -> CreaseModel:
        finger_geoms = {
            mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_GEOM, dual_arm.tip_geom(f))
            for f in dual_arm.FINGERTIPS
        }
        p = self.params
        return CreaseModel(
            self.model, self.flex_id, finger_geoms,
            CreaseRule(angle_deg=p.crease_angle_deg, force_n=p.crease_force_n,
                       hold_s=p.crease_hold_s, edge_share=edge_share),
        )

    def _interior(self) -> np.ndarray:
        xy, edge = self.rest_points[:, :2], 1e-6
        return np.flatnonzero(((xy > edge) & (xy < np.array(self.size_m) - edge)).all(axis=1))

    def _refine_mesh(self) -> None:
        """Once, when the crease rule first finds the paper pressed while bent sharp and no
        edge has creased yet: re-mesh the sheet with rows along the crease that the part
        folded onto the sheet implies (:mod:`paperhand.world.crease_estimate`), and carry the
        simulation over onto it (:mod:`paperhand.world.remesh`). Where nothing lies folded on
        the sheet yet, it waits for the next such press."""
        estimate = estimate_crease(self.mesh, self.sheet_to_world, self._vertices())
        if estimate is None or estimate.spread_m > REFINE_SPREAD_M:
            why = ("nothing lies folded on the sheet" if estimate is None else
                   f"the folded vertices disagree by {estimate.spread_m * 1000:.1f} mm")
            if len(self.refine_waits) < 10 and why not in [w for _, w in self.refine_waits]:
                self.refine_waits.append((float(self.data.time), why))
            return
        old = (self.model, self.data, self.flex_id, self.mesh)
        spacing = self.params.mesh_spacing_mm / 1000.0
        self._use_mesh(rows_along(self.size_m, spacing, estimate.point, estimate.direction))
        self._compile()
        ids, weights = carry_over(old, (self.model, self.data, self.flex_id, self.mesh))
        self.start_positions = np.einsum("nk,nkd->nd", weights, self.start_positions[ids])
        self.crease = self._crease_model(self.params.crease_row_share)
        self.pinch = self.pinch.carried_to(
            self.model, {n: self.vert0 + v for n, v in self.corners.items()}
        )
        self.layers = self.layers.carried_to(self.rest_points, self.mesh.triangles,
                                             self._interior(), spacing)
        self._robot.rebind(self.model, self.data)
        line = self._fold_line()
        across = np.array([-estimate.direction[1], estimate.direction[0]])
        self.refined = {
            "time_s": float(self.data.time),
            "folded_vertices": estimate.folded_vertices,
            "row_from_fold_line_mm": float(abs((line.mid - estimate.point) @ across) * 1000),
            "row_angle_to_fold_line_deg": float(np.degrees(np.arccos(min(1.0, abs(
                float(estimate.direction @ np.array([-line.normal[1], line.normal[0]]))))))),
        }

    @property
    def robot(self) -> HandArm:
        return self._robot

    def _vertices(self) -> np.ndarray:
        n = self.model.flex_vertnum[self.flex_id]
        return self.data.flexvert_xpos[self.vert0 : self.vert0 + n]

    def _grip(self, fingertip: str, closed: bool) -> None:
        self.pinch.command(fingertip, closed, self.data)

    def _after_step(self, data: mujoco.MjData) -> None:
        self.crease.after_step(data)
        if (self.params.refine_mesh and not self.refined and self.crease.applied_now
                and not self.crease.state.creased_at and self.crease.state.pressed_since):
            self._refine_mesh()
            data = self.data
        self.pinch.after_step(data)
        x = self._vertices()
        self._steps += 1
        if self._steps % LAYER_CHECK_STEPS == 0:
            self.layers.check(x, float(data.time))
        if x[:, 2].min() < -0.005 or np.abs(x[:, :2]).max() > TABLE_HALF_M:
            raise RobotFault("the sheet left the table", float(data.time))
        for f in dual_arm.FINGERTIPS:
            site = self._robot.fingertip_pose(f).position
            if site[2] < dual_arm.TIP_RADIUS_M * 0.4:
                raise RobotFault(f"fingertip {f} went through the sheet into the table",
                                 float(data.time))

    def point_position(self, name: str) -> np.ndarray:
        """Ground truth: where a named sheet point is now (m)."""
        vertices, weights = self.point_weights[name]
        return weights @ self._vertices()[vertices]

    def _fold_line(self) -> FoldLine:
        bring, onto = self.params.fold
        return FoldLine.between(self.sheet.point(bring), self.sheet.point(onto), self.size_m)

    def metrics(self) -> dict[str, Any]:
        bring, onto = self.params.fold
        p, q = self.point_position(bring), self.point_position(onto)
        line = self._fold_line()
        spacing = self.params.mesh_spacing_mm / 1000.0
        return {
            "fold": f"{bring}->{onto}",
            "corner_error_mm": float(np.linalg.norm(p[:2] - q[:2]) * 1000),
            "corner_error_3d_mm": float(np.linalg.norm(p - q) * 1000),
            **crease_report(line, self.rest_points, self.crease.edges,
                            self.crease.creased_edges(), spacing),
            "sheet_drift_mm": fixed_part_drift_mm(line, self.rest_points, self.start_positions,
                                                  self._vertices(), spacing),
            **self.layers.report(),
            "sheet_yaw_deg": float(np.degrees(self.yaw)),
            "sheet_offset_mm": [float(v * 1000) for v in self.offset],
            "crease_times_s": sorted(round(t, 3) for t in self.crease.state.creased_at.values()),
            "pinch_events": [f"{t:.3f} {f} {e}" for t, f, e in self.pinch.events],
            "mesh_vertices": len(self.rest_points),
            "mesh_refined": self.refined or None,
            "mesh_refine_waits": [f"{t:.3f} {why}" for t, why in self.refine_waits],
        }

    def truth_check(self, condition: str, params: Params) -> bool | None:
        if condition != "coincide":
            return None
        given = params.model_dump()
        first, second = given["points"]
        gap = self.point_position(first) - self.point_position(second)
        if given["in_plane"]:
            gap = gap[:2]
        return bool(np.linalg.norm(gap) * 1000 <= given["within_mm"])

    def close(self) -> None:
        self._robot.close()


def _rot2(yaw: float) -> np.ndarray:
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s], [s, c]])


def _is_corner(sheet: SheetSpec, name: str) -> bool:
    x, y = sheet.points[name]
    w, h = sheet.size_mm
    return x in (0.0, w) and y in (0.0, h)


def _scene_xml(
    params: OrigamiParams,
    sheet: SheetSpec,
    origin: np.ndarray,
    yaw: float,
    material: PaperMaterial,
    table_mu: float,
    corners: dict[str, int],
    mesh: SheetMesh,
) -> str:
    robot_body, actuators, sensors = dual_arm.robot_parts()
    w, h = params.camera_size_px
    corner_bodies = {n: f"{SHEET_NAME}_{v}" for n, v in corners.items()}
    return f"""<mujoco model="origami-table">
  <option timestep="{params.timestep_s}" integrator="discrete" solver="Newton" cone="elliptic"
    impratio="{params.impratio}" tolerance="{params.solver_tolerance}"
    iterations="{params.solver_iterations}">
    <flag refsafe="disable"/></option>
  <visual><global offwidth="{max(w, 640)}" offheight="{max(h, 480)}"/>
    <quality shadowsize="0" offsamples="0"/></visual>
  <asset>{sheet_assets(sheet)}{TABLE_MATERIAL}</asset>
  <worldbody>
    <light pos="0 0 1.2" dir="0 0 -1" castshadow="false" diffuse="0.8 0.8 0.8"/>
    <geom name="table" type="plane" size="{TABLE_HALF_M} {TABLE_HALF_M} 0.01" pos="0 0 0"
      material="table" friction="{table_mu}" priority="1" contype="2" conaffinity="2"
      solimp="{dual_arm.CONTACT_SOLIMP}" solref="{dual_arm.CONTACT_SOLREF}"/>
    <geom name="finger_stop" type="plane" size="{TABLE_HALF_M} {TABLE_HALF_M} 0.01"
      pos="0 0 {-params.finger_stop_mm / 1000.0}" group="3" rgba="0 0 0 0" friction="{table_mu}"
      priority="1" contype="1" conaffinity="1" solimp="{dual_arm.CONTACT_SOLIMP}"
      solref="{dual_arm.CONTACT_SOLREF}"/>
    <camera name="{CAMERA}" pos="0 0 0.55" xyaxes="1 0 0 0 1 0" fovy="40"/>
    {robot_body}
    {sheet_body(sheet, origin, yaw, mesh, material)}
  </worldbody>
  <equality>{pinch_equalities_xml(["m1", "m2"], corner_bodies)}</equality>
  <actuator>{actuators}</actuator>
  <sensor>{sensors}</sensor>
</mujoco>"""


def build(params: OrigamiParams, sheet: SheetSpec, seed: int) -> OrigamiWorld:
    return OrigamiWorld(params, sheet, seed)


WORLD = register_world(
    WorldSpec(
        name="origami-table",
        robot="dual-arm",
        params=OrigamiParams,
        summary="dual-arm robot, a 15 cm sheet of paper that creases, overhead RGB-D camera",
        build=build,
    )
)
