"""The dual-arm origami robot of Namiki & Yokosawa 2021 as MJCF, from a small typed builder.

Each arm: three linear sliders (X, Y, Z) and a three-joint wrist. The left arm carries the
two-fingered hand (fingers ``m1``, ``m2``, seven joints each, urethane cap; ``m1`` presses with
its nail); the right arm the three-fingered hand (``g1``..``g3``, four joints each: palm, root,
tip, tip rotation). Force and torque limits are those of the paper's Tables 1–3 (wrist torques
are the actuators' rated values). Bodies are gravity-compensated, as the real arms are.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

SLIDER_FORCE_N = (155.0, 155.0, 302.0)
WRIST_TORQUE_NM = (9.0, 4.0, 2.0)
LEFT_FINGER_TORQUE_NM = (0.29, 0.35, 0.44, 0.17, 0.11, 0.10, 0.11)
RIGHT_FINGER_TORQUE_NM = (0.7, 0.7, 0.29, 0.29)

PAD_FRICTION = 1.5
NAIL_FRICTION = 0.15
TIP_RADIUS_M = 0.006
TIP_RGBA = "0.3 0.3 0.32 1"
"""Grey urethane: outside every marker colour, so a fingertip is never seen as a marker (the
skin tone it had before read as orange, the colour of corner A)."""
CONTACT_SOLIMP = "0.9999 0.99999 0.001"
CONTACT_SOLREF = "0.002 1"
"""Two 1 ms steps, the stiffest MuJoCo allows: with the default 20 ms a fingertip pressing
paper on a table squeezes through the milligram flex vertices and puts over 90 % of its force on
the table, so a pin holds nothing."""


@dataclass(frozen=True)
class Finger:
    name: str
    base: tuple[float, float, float]
    axes: tuple[str, ...]
    lengths: tuple[float, ...]
    torques: tuple[float, ...]
    rest_deg: tuple[float, ...]
    friction: float
    park_deg: tuple[float, ...] = ()
    """Posture of the finger when it has no Cartesian target (curled out of the way)."""


@dataclass(frozen=True)
class Arm:
    name: str
    base: tuple[float, float, float]
    home: tuple[float, float, float]
    fingers: tuple[Finger, ...]


_AXIS = {"x": "1 0 0", "y": "0 1 0", "z": "0 0 1"}

LEFT_FINGER_AXES = ("z", "x", "y", "x", "y", "y", "x")
LEFT_FINGER_LENGTHS = (0.015, 0.045, 0.015, 0.045, 0.015, 0.040, 0.015)
LEFT_FINGER_REST = (0.0, 0.0, 25.0, 0.0, 35.0, 30.0, 0.0)
LEFT_FINGER_PARK = (0.0, 0.0, 60.0, 0.0, 70.0, 60.0, 0.0)
RIGHT_FINGER_AXES = ("z", "x", "x", "z")
RIGHT_FINGER_LENGTHS = (0.010, 0.065, 0.055, 0.008)
RIGHT_FINGER_REST = (0.0, -40.0, -60.0, 0.0)
RIGHT_FINGER_PARK = (0.0, -90.0, -90.0, 0.0)

LEFT = Arm(
    "left",
    base=(0.0, 0.0, 0.0),
    home=(-0.20, 0.10, 0.20),
    fingers=(
        Finger("m1", (0.0, 0.025, 0.0), LEFT_FINGER_AXES, LEFT_FINGER_LENGTHS,
               LEFT_FINGER_TORQUE_NM, LEFT_FINGER_REST, NAIL_FRICTION, LEFT_FINGER_PARK),
        Finger("m2", (0.0, -0.025, 0.0), LEFT_FINGER_AXES, LEFT_FINGER_LENGTHS,
               LEFT_FINGER_TORQUE_NM, LEFT_FINGER_REST, PAD_FRICTION, LEFT_FINGER_PARK),
    ),
)
RIGHT = Arm(
    "right",
    base=(0.0, 0.0, 0.0),
    home=(0.25, -0.20, 0.22),
    fingers=tuple(
        Finger(f"g{i + 1}", base, RIGHT_FINGER_AXES, RIGHT_FINGER_LENGTHS,
               RIGHT_FINGER_TORQUE_NM, RIGHT_FINGER_REST, PAD_FRICTION, RIGHT_FINGER_PARK)
        for i, base in enumerate(((0.025, -0.02, 0.0), (-0.025, -0.02, 0.0), (0.0, 0.025, 0.0)))
    ),
)
ARMS = (LEFT, RIGHT)
FINGERTIPS = tuple(f.name for arm in ARMS for f in arm.fingers)


def slider_names(arm: Arm) -> list[str]:
    return [f"{arm.name}_{axis}" for axis in "xyz"]


def wrist_names(arm: Arm) -> list[str]:
    return [f"{arm.name}_wrist{i}" for i in (1, 2, 3)]


def finger_joint_names(finger: Finger) -> list[str]:
    return [f"{finger.name}_j{i + 1}" for i in range(len(finger.axes))]


def tip_geom(finger: str) -> str:
    return f"{finger}_tip"


def tip_site(finger: str) -> str:
    return f"{finger}_tip_site"


def _finger_xml(finger: Finger) -> str:
    close = ""
    xml = f'<body name="{finger.name}_base" pos="{_v(finger.base)}">'
    z = 0.0
    for i, (axis, length, torque_nm, rest) in enumerate(
        zip(finger.axes, finger.lengths, finger.torques, finger.rest_deg, strict=True)
    ):
        name = f"{finger.name}_j{i + 1}"
        xml += (
            f'<body name="{name}_link" pos="0 0 {-z:.4f}" gravcomp="1">'
            f'<joint name="{name}" axis="{_AXIS[axis]}" range="-120 120" ref="0" '
            f'damping="0.002" armature="0.0005"/>'
            f'<geom type="capsule" fromto="0 0 0 0 0 {-length:.4f}" size="0.004" mass="0.01" '
            f'contype="0" conaffinity="0" rgba="0.55 0.55 0.6 1"/>'
        )
        z = length
        close += "</body>"
        del torque_nm, rest
    xml += (
        f'<body name="{finger.name}_tip_body" pos="0 0 {-z:.4f}" gravcomp="1">'
        f'<geom name="{tip_geom(finger.name)}" type="sphere" size="{TIP_RADIUS_M}" mass="0.005" '
        f'friction="{finger.friction} 0.005 0.0001" priority="2" solimp="{CONTACT_SOLIMP}" '
        f'solref="{CONTACT_SOLREF}" '
        f'condim="3" rgba="{TIP_RGBA}"/>'
        f'<site name="{tip_site(finger.name)}" size="0.002"/>'
        f'<site name="{finger.name}_ft_site" pos="0 0 0.02" size="0.001"/>'
        "</body>"
    )
    return xml + close + "</body>"


def _arm_xml(arm: Arm) -> str:
    sx, sy, sz = slider_names(arm)
    w1, w2, w3 = wrist_names(arm)
    hand = "".join(_finger_xml(f) for f in arm.fingers)
    return f"""
    <body name="{arm.name}_carriage" pos="{_v(arm.base)}" gravcomp="1">
      <joint name="{sx}" type="slide" axis="1 0 0" range="-0.4 0.4" damping="20"/>
      <joint name="{sy}" type="slide" axis="0 1 0" range="-0.4 0.4" damping="20"/>
      <joint name="{sz}" type="slide" axis="0 0 1" range="0.0 0.45" damping="20"/>
      <geom type="box" size="0.02 0.02 0.02" mass="1.0" contype="0" conaffinity="0"
        rgba="0.3 0.3 0.35 1"/>
      <body name="{arm.name}_wrist" gravcomp="1">
        <joint name="{w1}" axis="0 0 1" range="-180 180" damping="0.5"/>
        <joint name="{w2}" axis="1 0 0" range="-90 90" damping="0.5"/>
        <joint name="{w3}" axis="0 1 0" range="-90 90" damping="0.5"/>
        <geom type="box" size="0.018 0.035 0.008" pos="0 0 0.004" mass="0.2" contype="0"
          conaffinity="0" rgba="0.4 0.4 0.45 1"/>
        {hand}
      </body>
    </body>"""


def _actuators_xml(arm: Arm) -> str:
    out = []
    for joint, force in zip(slider_names(arm), SLIDER_FORCE_N, strict=True):
        out.append(_position(joint, 4000.0, 300.0, force))
    for joint, torque in zip(wrist_names(arm), WRIST_TORQUE_NM, strict=True):
        out.append(_position(joint, 60.0, 2.0, torque))
    for finger in arm.fingers:
        for joint, torque in zip(finger_joint_names(finger), finger.torques, strict=True):
            out.append(_position(joint, 6.0, 0.04, torque))
    return "".join(out)


def _position(joint: str, kp: float, kv: float, limit: float) -> str:
    return (
        f'<position name="{joint}_pd" joint="{joint}" kp="{kp}" kv="{kv}" '
        f'forcerange="{-limit} {limit}" forcelimited="true"/>'
    )


def ft_sensor(finger: str) -> str:
    """The force sensor of a fingertip: at its site in the tip body, read in the site's frame."""
    return f"{finger}_ft_force"


def _sensors_xml() -> str:
    return "".join(
        f'<force name="{ft_sensor(name)}" site="{name}_ft_site"/>' for name in FINGERTIPS
    )


def robot_parts() -> tuple[str, str, str]:
    """(worldbody, actuator, sensor) MJCF fragments of both arms."""
    body = "".join(_arm_xml(arm) for arm in ARMS)
    actuators = "".join(_actuators_xml(arm) for arm in ARMS)
    return body, actuators, _sensors_xml()


def home_positions() -> dict[str, float]:
    """Joint name -> home position (m or rad)."""
    home: dict[str, float] = {}
    for arm in ARMS:
        home.update(zip(slider_names(arm), arm.home, strict=True))
        home.update({name: 0.0 for name in wrist_names(arm)})
        for finger in arm.fingers:
            home.update(zip(finger_joint_names(finger), np.radians(finger.park_deg), strict=True))
    return home


def _v(values: tuple[float, ...]) -> str:
    return " ".join(f"{v:.4f}" for v in values)
