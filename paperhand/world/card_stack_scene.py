"""MJCF of the card-stack scene: the hand, a leaning stack of marked cards in a case, a camera.

Frames: the hand's base frame is the world frame; the stack lies along the line of direction
``d`` (yaw ``line_yaw_rad``) with normal ``n`` toward the feed finger. The cards stand on the
case floor, leaning back (top toward −n) on the case wall; a side wall closes the rear end.
The floor ends a little over half a card beyond the stack's leading edge, so a card fed out
far enough drops into the bin below. Card i (0 = top, nearest the feed finger) is staggered
``stagger`` behind card i−1 and carries a black marker strip at its rear edge.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from paperhand.robots import senoo_hand

CARD_CONTYPE = 'contype="2" conaffinity="1"'
CASE_CONTYPE = 'contype="1" conaffinity="2"'
UPPER_WALL_FROM_Z = 0.032
FLOOR_TOP_Z = 0.0
"""Height of the case floor's top face, on which the cards stand."""
DAMPRATIO = 3.0
"""Contact damping ratio (solref's second number)."""


@dataclass(frozen=True)
class StackGeometry:
    """Where the stack is, in the hand frame (metres, radians)."""

    count: int
    length: float
    height: float
    thickness: float
    mass: float
    line_yaw: float
    face_n: float
    """Front face's offset along n at the fingers' height."""
    leading_d: float
    """Top card's leading edge along d."""
    finger_z: float
    lean: float
    stagger: float
    marker_width: float
    floor_overhang: float
    """How far the floor reaches past the leading edge."""
    contact_margin: float = 0.0
    """Card–card contacts act this far apart (MuJoCo pair margin): thicker for collisions."""
    markers: bool = True
    """Black strips on the cards' rear edges, for the camera."""

    @property
    def back_offset(self) -> float:
        """normal · p of the last card's back face."""
        return (
            self.front_offset - self.count * self.thickness - (self.count - 1) * self.contact_margin
        )

    @property
    def d(self) -> np.ndarray:
        return np.array([np.cos(self.line_yaw), np.sin(self.line_yaw), 0.0])

    @property
    def n(self) -> np.ndarray:
        return np.array([-np.sin(self.line_yaw), np.cos(self.line_yaw), 0.0])

    @property
    def normal(self) -> np.ndarray:
        """The cards' face normal (leaned), pointing toward the feed finger."""
        return np.cos(self.lean) * self.n + np.sin(self.lean) * np.array([0.0, 0.0, 1.0])

    @property
    def up(self) -> np.ndarray:
        return -np.sin(self.lean) * self.n + np.cos(self.lean) * np.array([0.0, 0.0, 1.0])

    @property
    def front_offset(self) -> float:
        """normal · p of the top card's front face."""
        return self.face_n * np.cos(self.lean) + self.finger_z * np.sin(self.lean)

    def card_centre(self, i: int) -> np.ndarray:
        t = self.thickness
        z = 0.5 * self.height * np.cos(self.lean) + 0.5 * t * np.sin(self.lean) + 2e-5
        offset = self.front_offset - (i + 0.5) * t - i * self.contact_margin
        n = (offset - z * np.sin(self.lean)) / np.cos(self.lean)
        along = self.leading_d - 0.5 * self.length - i * self.stagger
        return along * self.d + n * self.n + np.array([0.0, 0.0, z])

    def rest_rear_d(self, i: int) -> float:
        return self.leading_d - self.length - i * self.stagger

    def frame_quat(self) -> np.ndarray:
        """Quaternion (w, x, y, z) of the card frame: x along d, y along normal, z along up."""
        quat = np.empty(4)
        mujoco.mju_mat2Quat(quat, np.column_stack([self.d, self.normal, self.up]).ravel())
        return quat


def _vec(v: np.ndarray) -> str:
    return " ".join(f"{x:.6g}" for x in v)


def _cards(g: StackGeometry, quat: str) -> str:
    half = f"{g.length / 2:.6g} {g.thickness / 2:.6g} {g.height / 2:.6g}"
    mark = f"{g.marker_width / 2:.6g} {g.thickness / 2 + 1e-5:.6g} {g.height / 2 - 1e-4:.6g}"
    mark_pos = f"{-g.length / 2 + g.marker_width / 2:.6g} 0 0"
    bodies = []
    marker = (
        f"""
    <geom type="box" size="{mark}" pos="{mark_pos}" rgba="0.02 0.02 0.02 1" contype="0"
          conaffinity="0" mass="0"/>"""
        if g.markers
        else ""
    )
    for i in range(g.count):
        bodies.append(
            f"""
  <body name="card{i}" pos="{_vec(g.card_centre(i))}" quat="{quat}">
    <freejoint name="card{i}"/>
    <geom name="card{i}" type="box" size="{half}" mass="{g.mass:.6g}" friction="0.1 0.005 0.0001"
          rgba="0.96 0.96 0.94 1" {CARD_CONTYPE}/>{marker}
  </body>"""
        )
    return "".join(bodies)


@dataclass(frozen=True)
class Follower:
    """A plate behind the last card on a slide joint along the cards' normal, pushed toward
    the fingers by a long spring (``force`` at the start, falling ``rate`` per metre
    travelled) through a damper, as card dispensers keep the stack against their feed. The
    damper makes it a wall on the time of a stroke and lets it follow the thinning stack
    over seconds. Its track carries its weight (gravity compensated)."""

    force: float
    """N, at the start."""
    rate: float
    """N/m."""
    damping: float
    """N·s/m."""
    back_travel: float
    """m the plate can be pushed back from where it starts, before its stop."""
    mass: float = 0.02

    def joint(self, travel: float) -> str:
        return (
            f'<joint name="follower" type="slide" axis="0 1 0" '
            f'range="{-self.back_travel:.6g} {travel:.6g}" '
            f'stiffness="{self.rate:.6g}" springref="{self.force / self.rate:.6g}" '
            f'damping="{self.damping:.6g}" armature="0"/>'
        )


FINGER_SLOT_HALF_HEIGHT = 0.008
"""Half the height of the follower plate's slot around the fingers' plane (the fingertips'
card-contact geoms reach 6 mm above and below it)."""


def _follower_plate(
    g: StackGeometry, geom: str, mass: float, half_len: float, wall_t: float, half_h: float
) -> str:
    """The follower plate's geoms, in its own frame (x along d, z up the leaned plate).

    In front of the last card's rest leading edge no card lies between the plate and the feed
    finger, so there the plate has a slot at the fingers' height: the feed tip's stroke runs
    through it instead of striking the plate and holding it (and the last cards) back as the
    stack thins. Above and below the slot the plate still backs the staircase of card fronts.
    """
    front = g.leading_d - 0.004
    rear = front - 2 * half_len
    slot_from = max(min(g.leading_d - (g.count - 1) * g.stagger, front), rear)
    mid = 0.5 * (rear + front)
    # (x half-length, z half-height, x centre, z centre) of each piece
    pieces = [((slot_from - rear) / 2, half_h, 0.5 * (rear + slot_from) - mid, 0.0)]
    if front - slot_from > 1e-4:
        # the fingers' plane, in the plate's height coordinate on its front face
        centre_z = half_h * np.cos(g.lean)
        u = (g.finger_z - centre_z - 0.5 * wall_t * np.sin(g.lean)) / np.cos(g.lean)
        x = 0.5 * (slot_from + front) - mid
        for low, high in (
            (-half_h, u - FINGER_SLOT_HALF_HEIGHT),
            (u + FINGER_SLOT_HALF_HEIGHT, half_h),
        ):
            if high - low > 1e-4:
                pieces.append(((front - slot_from) / 2, (high - low) / 2, x, (low + high) / 2))
    area = sum(hx * hz for hx, hz, _, _ in pieces)
    names = ["case_wall", "case_wall_below_slot", "case_wall_above_slot"]
    return "\n    ".join(
        f'<geom name="{name}" type="box" size="{hx:.6g} {wall_t / 2:.6g} {hz:.6g}" '
        f'pos="{cx:.6g} 0 {cz:.6g}" mass="{mass * hx * hz / area:.6g}" {geom}/>'
        for name, (hx, hz, cx, cz) in zip(names, pieces, strict=False)
    )


def _back_wall(
    g: StackGeometry,
    quat: str,
    size: tuple[float, float, float],
    pos: np.ndarray,
    fric: str,
    follower: Follower | None,
) -> str:
    half_len, half_t, half_h = size
    look = f'{fric} rgba="0.4 0.35 0.3 1" {CASE_CONTYPE}'
    if follower is None:
        return (
            f'  <geom name="case_wall" type="box" size="{half_len:.6g} {half_t} {half_h:.6g}" '
            f'{look} pos="{_vec(pos)}" quat="{quat}"/>'
        )
    travel = g.count * (g.thickness + g.contact_margin) + 0.002
    plate = _follower_plate(g, look, follower.mass, half_len, 2 * half_t, half_h)
    return f"""  <body name="follower" pos="{_vec(pos)}" quat="{quat}" gravcomp="1">
    {follower.joint(travel)}
    {plate}
  </body>"""


def _case(g: StackGeometry, quat: str, case_friction: float, follower: Follower | None) -> str:
    back_rear = g.rest_rear_d(g.count - 1)
    wall_t, side_t = 0.003, 0.003
    fric = f'friction="{case_friction} 0.005 0.0001"'
    # back wall: a leaned plate behind the last card, from the side wall to just before the edge
    wall_from, wall_to = back_rear - side_t, g.leading_d - 0.004
    wall_mid = 0.5 * (wall_from + wall_to)
    back_offset = g.back_offset - 0.5 * wall_t - 1e-5
    z = 0.032 * np.cos(g.lean)
    n = (back_offset - z * np.sin(g.lean)) / np.cos(g.lean)
    wall_pos = wall_mid * g.d + n * g.n + np.array([0, 0, z])
    wall_size = ((wall_to - wall_from) / 2, wall_t / 2, 0.032)
    # above the fingers the wall runs on past the edge: fed cards lean on it, not fall back
    upper_from, upper_to = wall_to, g.leading_d + 0.1
    upper_half_h = 0.5 * (0.06 - UPPER_WALL_FROM_Z)
    uz = (UPPER_WALL_FROM_Z + upper_half_h) * np.cos(g.lean)
    un = (back_offset - uz * np.sin(g.lean)) / np.cos(g.lean)
    upper_pos = 0.5 * (upper_from + upper_to) * g.d + un * g.n + np.array([0, 0, uz])
    side_pos = (back_rear - 0.0003 - side_t / 2) * g.d + (g.face_n - 0.01) * g.n
    side_pos[2] = 0.03
    floor_from, floor_to = back_rear - 0.02, g.leading_d + g.floor_overhang
    floor_pos = 0.5 * (floor_from + floor_to) * g.d + (g.face_n - 0.01) * g.n
    floor_pos[2] = FLOOR_TOP_Z - 0.005
    backdrop = (g.face_n - 0.09) * g.n + np.array([0.0, 0.0, 0.05])
    yaw_quat = f"{np.cos(g.line_yaw / 2):.6g} 0 0 {np.sin(g.line_yaw / 2):.6g}"
    return f"""
  <geom name="case_floor" type="box" size="{(floor_to - floor_from) / 2:.6g} 0.04 0.005"
        pos="{_vec(floor_pos)}" quat="{yaw_quat}" {fric} rgba="0.35 0.3 0.25 1" {CASE_CONTYPE}/>
{_back_wall(g, quat, wall_size, wall_pos, fric, follower)}
  <geom name="case_wall_upper" type="box"
        size="{(upper_to - upper_from) / 2:.6g} {wall_t / 2} {upper_half_h:.6g}"
        pos="{_vec(upper_pos)}" quat="{quat}" {fric} rgba="0.4 0.35 0.3 0.6" {CASE_CONTYPE}/>
  <geom name="case_side" type="box" size="{side_t / 2} 0.02 0.03" pos="{_vec(side_pos)}"
        quat="{yaw_quat}" {fric} rgba="0.4 0.35 0.3 1" {CASE_CONTYPE}/>
  <geom name="backdrop" type="box" size="0.3 0.002 0.15" pos="{_vec(backdrop)}"
        quat="{yaw_quat}" rgba="0.55 0.58 0.6 1" contype="0" conaffinity="0"/>
  <geom name="bin" type="box" size="0.3 0.3 0.005" pos="0 0 -0.085" {fric}
        rgba="0.2 0.2 0.22 1" {CASE_CONTYPE}/>"""


def _pairs(frictions: np.ndarray, solref: float, margin: float) -> str:
    """One pair per interface; cards two apart also collide (where the card between is
    absent), with the mean friction, so that no card can pass through another."""
    pairs = [(i, i + 1, mu) for i, mu in enumerate(frictions)]
    mean = float(np.mean(frictions)) if len(frictions) else 0.0
    pairs += [(i, i + 2, mean) for i in range(len(frictions) - 1)]
    return "\n".join(
        f'    <pair geom1="card{i}" geom2="card{j}" condim="3" '
        f'friction="{mu:.6g} {mu:.6g} 0.005 0.0001 0.0001" solref="{solref:.6g} {DAMPRATIO}" '
        f'margin="{margin:.6g}"/>'
        for i, j, mu in pairs
    )


@dataclass(frozen=True)
class CameraRig:
    """The stack camera: ``distance`` in front of the face, optical axis through the rest
    rear edge of the top card plus ``axis_x`` along d, at ``height`` on the cards."""

    width: int
    height_px: int
    distance: float
    axis_x: float
    height: float
    mm_per_px: float

    @property
    def fovy_deg(self) -> float:
        half = 0.5 * self.height_px * self.mm_per_px / 1000.0
        return float(np.degrees(2 * np.arctan(half / self.distance)))


def _camera(g: StackGeometry, rig: CameraRig) -> str:
    along = g.rest_rear_d(0) + rig.axis_x
    offset = g.front_offset
    n = (offset - rig.height * np.sin(g.lean)) / np.cos(g.lean)
    on_face = along * g.d + n * g.n + np.array([0.0, 0.0, rig.height])
    pos = on_face + rig.distance * g.normal
    right = -g.d
    return (
        f'  <camera name="stack" pos="{_vec(pos)}" xyaxes="{_vec(right)} {_vec(g.up)}" '
        f'fovy="{rig.fovy_deg:.6g}"/>'
    )


def scene_xml(
    g: StackGeometry,
    mount: senoo_hand.HandMount,
    frictions: np.ndarray,
    rig: CameraRig,
    timestep: float,
    case_friction: float,
    tip_friction: float,
    impratio: float = 10.0,
    follower: Follower | None = None,
    extra: tuple[str, str] = ("", ""),
) -> str:
    """``extra``: (worldbody elements, sensor elements) a world adds, e.g. the laser gauge."""
    quat = _vec(g.frame_quat())
    return f"""<mujoco model="card-stack">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="{timestep}" integrator="implicitfast" solver="Newton" cone="elliptic"
          impratio="{impratio:.6g}" iterations="50" ls_iterations="20"/>
  <visual>
    <quality shadowsize="0" offsamples="0"/>
    <map znear="0.01"/>
    <headlight ambient="0.6 0.6 0.6" diffuse="0.4 0.4 0.4" specular="0 0 0"/>
  </visual>
  <default>
    <geom solref="{2 * timestep:.6g} {DAMPRATIO}"/>
    <joint damping="0.002" armature="5e-5"/>
  </default>
  <worldbody>
{_camera(g, rig)}
{senoo_hand.hand_body(mount, tip_friction)}
{_case(g, quat, case_friction, follower)}
{_cards(g, quat)}
{extra[0]}
  </worldbody>
  <sensor>
{extra[1]}
  </sensor>
  <contact>
{_pairs(frictions, 2 * timestep, g.contact_margin)}
  </contact>
  <actuator>
{senoo_hand.hand_actuators()}
  </actuator>
</mujoco>
"""
