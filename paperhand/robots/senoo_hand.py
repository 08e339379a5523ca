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
