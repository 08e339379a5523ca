"""The ``card-stack`` world: business cards standing in a case, pinched by the Senoo hand.

Friction between cards i and i+1 is μ_i = μ0 + δ_i, δ_i drawn per run (``uniform`` on
[−spread, spread] or ``normal`` with σ = spread, clipped at ``friction_min``); each interface
is its own MuJoCo ``<pair>``, so which cards a stroke drags is decided by contact friction.
Ground truth (which cards left the stack, singly or together) is only in :meth:`metrics`.
"""

from __future__ import annotations

import math
import zlib
from typing import Any, Literal

import mujoco
import numpy as np
from pydantic import Field, model_validator

from paperhand.params import Params
from paperhand.robots import senoo_hand
from paperhand.robots.mujoco_handarm import CameraSpec, Fingertip, HandArmLayout, MuJoCoHandArm
from paperhand.robots.pd import PDGains
from paperhand.sheet import SheetSpec
from paperhand.world.base import SimWorld, WorldSpec, register_world
from paperhand.world.card_stack_laser import NAMES, LaserRig
from paperhand.world.card_stack_scene import CameraRig, Follower, StackGeometry, scene_xml
from paperhand.world.card_stack_truth import StackTruth

FEED_CONTACT_D, FEED_CONTACT_N = -0.0932016, 0.0160299
"""Centre of the feed fingertip at its Table 1 stroke boundary (the pressing extreme, the
middle of the path's flank along the face), in the stack's (d, n) coordinates, m."""
LINE_YAW_RAD = math.radians(-10.0)


def stack_frame_mm(points_m: np.ndarray, press_depth_mm: float = 2.5) -> np.ndarray:
    """Hand-frame points (m, N×3) as (x, y) in mm in the stack's frame with the default
    placement: x along the cards from the top card's rest leading edge, y along the face
    normal from the front face at the fingers' height (the feed finger's side positive)."""
    d = np.array([math.cos(LINE_YAW_RAD), math.sin(LINE_YAW_RAD)])
    n = np.array([-math.sin(LINE_YAW_RAD), math.cos(LINE_YAW_RAD)])
    face = FEED_CONTACT_N - senoo_hand.FINGERTIP_RADIUS_M + press_depth_mm / 1000.0
    edge = FEED_CONTACT_D + CardStackParams.model_fields["contact_from_edge_mm"].default / 1000.0
    xy = np.asarray(points_m)[:, :2]
    return np.column_stack([xy @ d - edge, xy @ n - face]) * 1000.0


class CardStackParams(Params):
    """World parameters; ``count`` and sizes come from the task's ``stack:``."""

    friction_mu0: float = Field(0.35, gt=0.0, le=2.0, description="mean card–card friction")
    friction_spread: float = Field(0.1, ge=0.0, le=1.0, description="δ range (uniform) or σ")
    friction_distribution: Literal["uniform", "normal"] = "uniform"
    friction_min: float = Field(0.05, gt=0.0, description="no interface below this")
    friction_values: tuple[float, ...] | None = Field(
        None, description="explicit μ_i per interface (top first) instead of random draws"
    )
    case_friction: float = Field(0.8, gt=0.0, le=3.0, description="floor and walls vs card")
    fingertip_friction: float = Field(1.5, gt=0.0, le=3.0, description="rubber vs card")
    press_depth_mm: float = Field(2.5, ge=0.5, le=6.0, description="feed tip into the face")
    contact_from_edge_mm: float = Field(
        10.0, ge=2.0, le=40.0, description="feed contact behind the top card's leading edge"
    )
    lean_deg: float = Field(20.0, ge=0.0, le=30.0, description="back onto the wall")
    stagger_mm: float = Field(1.0, gt=0.0, le=5.0, description="card i+1 behind card i")
    floor_overhang_mm: float = Field(
        15.0, ge=10.0, le=200.0, description="floor past the leading edge; beyond it, the bin"
    )
    truth_x_thd_mm: float = Field(
        12.0, gt=0.0, description="ground truth counts sheets fed at once past this (= x_thd)"
    )
    timestep_s: float = Field(0.00025, gt=0.0, le=0.002, description="0.5 ms lets cards swap")
    impratio: float = Field(
        10.0, ge=1.0, le=100.0, description="MuJoCo impratio: friction constraints this much stiffer"
    )
    card_contact_margin_mm: float = Field(
        0.0, ge=0.0, le=0.5, description="card–card contacts act this far apart"
    )
    follower_force_n: float = Field(
        0.0, ge=0.0, le=5.0, description="follower plate's push at the start; 0: a fixed wall"
    )
    follower_rate_n_per_mm: float = Field(
        0.01, gt=0.0, le=10.0, description="follower spring: push lost per mm travelled"
    )
    follower_damping_ns_per_mm: float = Field(
        0.5, gt=0.0, le=100.0, description="follower damper: a wall during a stroke"
    )
    follower_back_travel_mm: float = Field(
        10.0,
        gt=0.0,
        le=50.0,
        description="how far the stack can push the follower back before a stop: a spring "
        "follower yields over its spring's travel (the plate retreats up to 1.9 mm under a "
        "10-card stack; a 1 mm stop made that stack a rigid block under the feed tip)",
    )
    camera_width_px: int = Field(200, ge=32, le=1280)
    camera_height_px: int = Field(24, ge=8, le=960)
    camera_distance_mm: float = Field(80.0, gt=20.0)
    camera_view_mm: float = Field(110.0, gt=10.0, description="width seen on the cards")
    camera_axis_x_mm: float = Field(45.0, description="optical axis, past the rest rear edge")
    camera_band_height_mm: float = Field(40.0, gt=5.0, description="band centre on the card")
    camera_coarse_meshes: bool = Field(
        True, description="stack camera: round geoms coarse, box faces one quad (same image)"
    )
    laser_x_thd_mm: float = Field(
        12.0, gt=0.0, le=40.0, description="laser beams this far past the rest leading edge"
    )
    laser_sep_mm: float = Field(
        55.0, gt=0.0, le=80.0, description="x_sep laser past the rest leading edge"
    )
    laser_sep_near_mm: float = Field(
        45.0, gt=0.0, le=80.0, description="the x_sep laser's neighbour, nearer the stack"
    )
    laser_noise_um: float = Field(20.0, ge=0.0, le=200.0, description="laser noise σ per sensor")
    markers: bool = Field(True, description="black edge markers on the cards (for the camera)")
    image_noise_std: float = Field(0.0, ge=0.0, le=80.0, description="grey levels, Gaussian")
    exposure: float = Field(1.0, gt=0.0, le=4.0, description="multiplies the image")

    @model_validator(mode="after")
    def _friction_positive(self) -> CardStackParams:
        lowest = self.friction_mu0 - self.friction_spread
        if self.friction_distribution == "uniform" and lowest <= 0:
            raise ValueError("μ0 − spread must stay above 0 (a card–card friction ≤ 0)")
        if self.case_friction <= self.friction_mu0 + self.friction_spread:
            raise ValueError("case friction must exceed every card–card friction")
        if self.friction_values is not None and min(self.friction_values, default=1.0) <= 0:
            raise ValueError("every card–card friction in friction_values must be > 0")
        if self.fingertip_friction <= self.case_friction:
            raise ValueError("fingertip (rubber) friction must exceed the case friction")
        return self


def draw_frictions(p: CardStackParams, count: int, rng: np.random.Generator) -> np.ndarray:
    if p.friction_values is not None:
        if len(p.friction_values) != count - 1:
            raise ValueError(f"friction_values needs {count - 1} values for {count} cards")
        return np.array(p.friction_values, dtype=float)
    if p.friction_distribution == "uniform":
        delta = rng.uniform(-p.friction_spread, p.friction_spread, count - 1)
    else:
        delta = rng.normal(0.0, p.friction_spread, count - 1)
    high = p.case_friction * 0.95
    return np.clip(p.friction_mu0 + delta, p.friction_min, high)


GAINS = {
    "feed_mp": PDGains(12.0, 0.09),
    "feed_ip": PDGains(4.0, 0.025),
    "return_mp": PDGains(12.0, 0.09),
    "return_ip": PDGains(4.0, 0.025),
    "feed_abduction": PDGains(20.0, 0.2),
    "return_abduction": PDGains(20.0, 0.2),
    "middle_mp": PDGains(5.0, 0.05),
    "middle_ip": PDGains(2.0, 0.02),
    "wrist_flexion": PDGains(200.0, 2.0),
    "wrist_rotation": PDGains(200.0, 2.0),
}


def _image_effects(p: CardStackParams, seed: int, camera: str):
    """Exposure and noise; the noise of a frame depends only on (seed, camera, physics step),
    so frames an observer renders (trace, video) never change what the conditions see."""
    if p.image_noise_std == 0.0 and p.exposure == 1.0:
        return None
    camera_key = zlib.crc32(camera.encode())

    def post(rgb: np.ndarray, time_s: float) -> np.ndarray:
        image = rgb.astype(np.float32) * p.exposure
        if p.image_noise_std > 0.0:
            step = round(time_s / p.timestep_s)
            rng = np.random.default_rng([seed, 7919, camera_key, step])
            image += rng.normal(0.0, p.image_noise_std, image.shape).astype(np.float32)
        return np.clip(image, 0, 255).astype(np.uint8)

    return post


def _follower(p: CardStackParams) -> Follower | None:
    if p.follower_force_n == 0.0:
        return None
    return Follower(
        p.follower_force_n,
        p.follower_rate_n_per_mm * 1000.0,
        p.follower_damping_ns_per_mm * 1000.0,
        p.follower_back_travel_mm / 1000.0,
    )


class CardStackWorld(SimWorld):
    def __init__(self, params: CardStackParams, sheet: SheetSpec, seed: int) -> None:
        rng = np.random.default_rng(seed)
        count = sheet.count
        if count < 1:
            raise ValueError("a stack needs at least one card")
        mass = (sheet.mass_g if sheet.mass_g is not None else 1.5) / 1000.0
        length, height = (s / 1000.0 for s in sheet.size_mm)
        tip_r = senoo_hand.FINGERTIP_RADIUS_M
        face_n = FEED_CONTACT_N - tip_r + params.press_depth_mm / 1000.0
        self.geometry = StackGeometry(
            count=count,
            length=length,
            height=height,
            thickness=sheet.thickness_mm / 1000.0,
            mass=mass,
            line_yaw=LINE_YAW_RAD,
            face_n=face_n,
            leading_d=FEED_CONTACT_D + params.contact_from_edge_mm / 1000.0,
            finger_z=senoo_hand.HandMount().position[2],
            lean=math.radians(params.lean_deg),
            stagger=params.stagger_mm / 1000.0,
            marker_width=params.stagger_mm / 1000.0,
            floor_overhang=params.floor_overhang_mm / 1000.0,
            contact_margin=params.card_contact_margin_mm / 1000.0,
            markers=params.markers,
        )
        self.frictions = draw_frictions(params, count, rng)
        mm_per_px = params.camera_view_mm / params.camera_width_px
        self.rig = CameraRig(
            width=params.camera_width_px,
            height_px=params.camera_height_px,
            distance=params.camera_distance_mm / 1000.0,
            axis_x=params.camera_axis_x_mm / 1000.0,
            height=params.camera_band_height_mm / 1000.0,
            mm_per_px=mm_per_px,
        )
        self.laser = LaserRig(
            params.laser_x_thd_mm / 1000.0,
            params.laser_sep_mm / 1000.0,
            params.laser_sep_near_mm / 1000.0,
            noise=params.laser_noise_um * 1e-6,
        )
        self.xml = scene_xml(
            self.geometry,
            senoo_hand.HandMount(),
            self.frictions,
            self.rig,
            params.timestep_s,
            params.case_friction,
            params.fingertip_friction,
            params.impratio,
            _follower(params),
            self.laser.xml(self.geometry),
        )
        self.model = mujoco.MjModel.from_xml_string(self.xml)
        self.data = mujoco.MjData(self.model)
        self._initial_posture()
        mujoco.mj_forward(self.model, self.data)
        self.truth = StackTruth(self.model, self.geometry, params.truth_x_thd_mm)
        layout = HandArmLayout(
            name="senoo-hand",
            groups=senoo_hand.GROUPS,
            gains=GAINS,
            fingertips={
                "feed": Fingertip("feed_tip", ("feed_rubber", "feed_link")),
                "return": Fingertip("return_tip", ("return_rubber", "return_link")),
            },
            cameras={
                "stack": CameraSpec(
                    params.camera_width_px,
                    params.camera_height_px,
                    _image_effects(params, seed, "stack"),
                    coarse_meshes=params.camera_coarse_meshes,
                )
            },
            rangefinders=NAMES,
            range_noise=self.laser.post(seed, params.timestep_s),
        )
        self._robot = MuJoCoHandArm(self.model, self.data, layout, self.truth.watch)

    def _initial_posture(self) -> None:
        """Straight-ish fingers clear of the stack; the behaviours bring them in."""
        start = {"feed_mp": 0.165, "feed_ip": 1.4, "return_mp": -0.4, "return_ip": 1.4}
        for joint, angle in start.items():
            self.data.qpos[self.model.joint(joint).qposadr[0]] = angle

    @property
    def robot(self) -> MuJoCoHandArm:
        return self._robot

    def metrics(self) -> dict[str, Any]:
        out = self.truth.metrics(self.data)
        out["sim_time_s"] = float(self.data.time)
        singles = out["sheets_separated"]
        out["seconds_per_sheet"] = round(out["sim_time_s"] / singles, 3) if singles else None
        out["frictions"] = [round(float(m), 4) for m in self.frictions]
        out["camera_frames_rendered"] = self._robot.frames_rendered
        out["wall_physics_s"] = round(self._robot.wall_s["physics"], 3)
        out["wall_rendering_s"] = round(self._robot.wall_s["rendering"], 3)
        return out

    def truth_check(self, condition: str, params: Params) -> bool | None:
        if condition != "sheets_separated":
            return None
        singles = self.truth.metrics(self.data)["sheets_separated"]
        return bool(singles >= params.model_dump()["at_least"])

    def close(self) -> None:
        self._robot.close()


def build(params: CardStackParams, sheet: SheetSpec, seed: int) -> CardStackWorld:
    return CardStackWorld(params, sheet, seed)


register_world(
    WorldSpec(
        name="card-stack",
        robot="senoo-hand",
        params=CardStackParams,
        summary="business cards leaning in a case, per-interface random friction (Senoo 2024)",
        build=build,
    )
)
