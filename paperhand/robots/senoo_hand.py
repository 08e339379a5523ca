"""The high-speed three-fingered hand of Senoo et al. 2024, as a typed MJCF builder.

10 DOF: middle finger 2 (MP, IP), left (feed) and right (return) fingers 3 each (ab/adduction,
MP, IP), wrist 2 (flexion, rotation). Root links 65 mm, tip links 55 mm, finger bases 120 mm
apart. Angles in radians. The builder returns an MJCF ``<body>`` fragment (and the matching
actuator and sensor fragments) so that a world can place the hand in its own scene.
"""

from __future__ import annotations

from dataclasses import dataclass

ROOT_LINK_M = 0.065
TIP_LINK_M = 0.055
BASE_SEPARATION_M = 0.120
FINGERTIP_RADIUS_M = 0.006
PALM_HEIGHT_M = 0.065
"""The palm sits above the finger plane (clear of a standing stack); finger bases hang from it."""


@dataclass(frozen=True)
class JointLimit:
    lower_rad: float
    upper_rad: float
    torque_nm: float

    def contains(self, low: float, high: float) -> bool:
        return self.lower_rad <= low and high <= self.upper_rad


MP_LIMIT = JointLimit(-1.2, 1.2, 3.0)
IP_LIMIT = JointLimit(0.0, 1.9, 2.0)
ABDUCTION_LIMIT = JointLimit(-0.5, 0.5, 3.0)
WRIST_LIMIT = JointLimit(-1.5, 1.5, 10.0)

FINGERS = ("feed", "return", "middle")
"""Left finger feeds, right finger returns (as in the paper); the middle finger is idle."""

JOINTS: dict[str, JointLimit] = {
    "wrist_flexion": WRIST_LIMIT,
    "wrist_rotation": WRIST_LIMIT,
    "feed_abduction": ABDUCTION_LIMIT,
    "feed_mp": MP_LIMIT,
    "feed_ip": IP_LIMIT,
    "return_abduction": ABDUCTION_LIMIT,
    "return_mp": MP_LIMIT,
    "return_ip": IP_LIMIT,
    "middle_mp": MP_LIMIT,
    "middle_ip": IP_LIMIT,
}

GROUPS: dict[str, tuple[str, ...]] = {
    "feed_finger": ("feed_mp", "feed_ip"),
    "return_finger": ("return_mp", "return_ip"),
    "posture": (
        "wrist_flexion",
        "wrist_rotation",
        "feed_abduction",
        "return_abduction",
        "middle_mp",
        "middle_ip",
    ),
}


def stroke_within_limits(joint: str, offset_rad: float, amplitude_rad: float) -> tuple[bool, str]:
    """Whether θ = α sin(·) + β stays inside ``joint``'s range; the message says by how much."""
    limit = JOINTS[joint]
    low, high = offset_rad - abs(amplitude_rad), offset_rad + abs(amplitude_rad)
    if limit.contains(low, high):
        return True, ""
    return False, (
        f"{joint} would sweep [{low:.3f}, {high:.3f}] rad, beyond its range "
        f"[{limit.lower_rad}, {limit.upper_rad}] rad"
    )


@dataclass(frozen=True)
class HandMount:
    """How the hand sits in a scene: the palm's position (m) and each finger's mounted yaw.

    Finger flexion axes are vertical (+z), so with spins held at 0 the feed and return fingers
    move in the horizontal plane at the mount's height. ``feed_yaw_rad``/``return_yaw_rad``
    are the directions of the straight fingers in that plane (set by the spin mechanism).
    The paper gives no mounting angles; these make the Table 1 feed path's long axis lie
    closer to a stack line at −10° (its Fig. 12: the path "follows the surface direction of the
    diagonally placed paper bundle"), so the feed tip slides along the front face over the
    path's flank, and put the return path's pressing end beyond the stack's leading edge.
    """

    position: tuple[float, float, float] = (0.0, 0.0, 0.02)
    feed_yaw_rad: float = 2.5482
    return_yaw_rad: float = 2.0944


_CARD_CONTACT = 'contype="1" conaffinity="3"'
_VISUAL = 'contype="0" conaffinity="0"'


def _finger(name: str, base: tuple[float, float], yaw: float, tip_friction: float) -> str:
    mp, ip = JOINTS[f"{name}_mp"], JOINTS[f"{name}_ip"]
    spin = JOINTS.get(f"{name}_abduction")
    spin_joint = (
        f'<joint name="{name}_abduction" type="hinge" axis="1 0 0" '
        f'range="{spin.lower_rad} {spin.upper_rad}"/>'
        if spin
        else ""
    )
    r = FINGERTIP_RADIUS_M
    return f"""
    <body name="{name}_base" pos="{base[0]} {base[1]} 0" euler="0 0 {yaw}">
      {spin_joint}
      <geom type="cylinder" size="0.007 0.03" pos="0 0 0.03" rgba="0.3 0.3 0.35 1" mass="0.05"
            {_VISUAL}/>
      <body name="{name}_root">
        <joint name="{name}_mp" type="hinge" axis="0 0 1" range="{mp.lower_rad} {mp.upper_rad}"/>
        <geom type="capsule" fromto="0 0 0 {ROOT_LINK_M} 0 0" size="0.008" mass="0.04"
              rgba="0.55 0.55 0.6 1" {_VISUAL}/>
        <body name="{name}_tip_link" pos="{ROOT_LINK_M} 0 0">
          <joint name="{name}_ip" type="hinge" axis="0 0 1" range="{ip.lower_rad} {ip.upper_rad}"/>
          <geom name="{name}_link" type="capsule" fromto="0 0 0 {TIP_LINK_M - r} 0 0"
                size="0.005" mass="0.02" rgba="0.55 0.55 0.6 1" {_CARD_CONTACT}/>
          <geom name="{name}_rubber" type="sphere" pos="{TIP_LINK_M} 0 0" size="{r}" mass="0.005"
                friction="{tip_friction} 0.005 0.0001" rgba="0.85 0.45 0.2 1" {_CARD_CONTACT}/>
          <site name="{name}_tip" pos="{TIP_LINK_M} 0 0" size="0.002"/>
        </body>
      </body>
    </body>"""


def hand_body(mount: HandMount, tip_friction: float = 1.5) -> str:
    """The ``<body>`` of the hand with its 10 joints (world frame = the hand's base frame)."""
    x, y, z = mount.position
    wf, wr = JOINTS["wrist_flexion"], JOINTS["wrist_rotation"]
    half = BASE_SEPARATION_M / 2
    return f"""
  <body name="hand_mount" pos="{x} {y} {z}">
    <body name="wrist">
      <joint name="wrist_flexion" type="hinge" axis="0 1 0" range="{wf.lower_rad} {wf.upper_rad}"/>
      <geom type="sphere" size="0.012" mass="0.1" rgba="0.3 0.3 0.35 1" {_VISUAL}/>
      <body name="palm">
        <joint name="wrist_rotation" type="hinge" axis="1 0 0"
               range="{wr.lower_rad} {wr.upper_rad}"/>
        <geom type="box" pos="0 0 {PALM_HEIGHT_M}" size="0.02 {half + 0.012} 0.01" mass="0.3"
              rgba="0.25 0.25 0.3 1" {_VISUAL}/>
        {_finger("feed", (0.0, half), mount.feed_yaw_rad, tip_friction)}
        {_finger("return", (0.0, -half), mount.return_yaw_rad, tip_friction)}
        <body name="middle_base" pos="0 0 {PALM_HEIGHT_M + 0.01}" euler="0 -1.5708 0">
          <body name="middle_root">
            <joint name="middle_mp" type="hinge" axis="0 1 0"
                   range="{MP_LIMIT.lower_rad} {MP_LIMIT.upper_rad}"/>
            <geom type="capsule" fromto="0 0 0 {ROOT_LINK_M} 0 0" size="0.008" mass="0.04"
                  rgba="0.55 0.55 0.6 1" {_VISUAL}/>
            <body name="middle_tip_link" pos="{ROOT_LINK_M} 0 0">
              <joint name="middle_ip" type="hinge" axis="0 1 0"
                     range="{IP_LIMIT.lower_rad} {IP_LIMIT.upper_rad}"/>
              <geom type="capsule" fromto="0 0 0 {TIP_LINK_M} 0 0" size="0.006" mass="0.02"
                    rgba="0.55 0.55 0.6 1" {_VISUAL}/>
            </body>
          </body>
        </body>
      </body>
    </body>
  </body>"""


def hand_actuators() -> str:
    """One torque motor per joint, named as the joint, limited to the joint's torque."""
    return "\n".join(
        f'    <motor name="{j}" joint="{j}" ctrllimited="true" '
        f'ctrlrange="{-lim.torque_nm} {lim.torque_nm}"/>'
        for j, lim in JOINTS.items()
    )
