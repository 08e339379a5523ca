"""The laser thickness gauge of Senoo et al. §6.2: two reflective laser displacement sensors
facing each other across the fed cards, past the stack's leading edge.

Each is a MuJoCo ``rangefinder`` on a site of the world body (so its ray ignores the case and
sees cards and fingers only), looking along the cards' normal; the front one from in front of
the top card's face, the back one from behind the stack's back face, both where the beams
cross the card plane ``past_edge`` beyond the top card's rest leading edge, ``height`` up the
cards (between the fingers' plane and the case's upper wall); a third, in front only,
``sep_past_edge`` beyond the edge, where a sheet reaches just before it drops, and a fourth
beside it ``sep_near_past_edge`` beyond the edge, nearer the stack. With nothing between them
neither ray hits a card; with cards between them, the gap less both readings is the thickness
of what was fed. Readings carry Gaussian noise (``noise`` m, tens of µm as the paper says of
such sensors) drawn from (seed, sensor, physics step) alone.
"""

from __future__ import annotations

import zlib
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from paperhand.world.card_stack_scene import StackGeometry

FRONT, BACK = "laser_front", "laser_back"
SEP = "laser_sep"
"""A third sensor farther out, in front, where only a sheet about to drop reaches (x_sep): it
detects a sheet by the step in distance (out there sheets lean back toward the upper wall, so
a thickness reading would need a sensor inside the wall)."""
SEP_NEAR = "laser_sep_near"
"""Like ``SEP``, nearer the stack: a sheet whose edge stopped at x_sep and slipped back out of
that beam still crosses this one, where a sheet that dropped off is gone from both."""


NAMES = (FRONT, BACK, SEP, SEP_NEAR)


@dataclass(frozen=True)
class LaserRig:
    past_edge: float
    """Where the beams cross the card plane, beyond the top card's rest leading edge (m)."""
    sep_past_edge: float = 0.055
    """Where the x_sep beam crosses it (m)."""
    sep_near_past_edge: float = 0.045
    """Where the beam beside it, nearer the stack, crosses it (m)."""
    height: float = 0.031
    """Up the card face (m): the back beam stays above the fingers (z ≤ 26 mm) and below the
    case's upper wall (from 32 mm)."""
    front_standoff: float = 0.03
    """Front sensor to the top card's rest face (m)."""
    back_standoff: float = 0.005
    """Back sensor behind the top card's rest face (m), behind what is fed."""
    noise: float = 20e-6

    @property
    def gap(self) -> float:
        """Distance between the two sensors (m), the rig's calibration."""
        return self.front_standoff + self.back_standoff

    def crossing(self, g: StackGeometry, past_edge: float) -> np.ndarray:
        along = g.leading_d + past_edge
        offset = g.front_offset
        n = (offset - self.height * np.sin(g.lean)) / np.cos(g.lean)
        return along * g.d + n * g.n + np.array([0.0, 0.0, self.height])

    def xml(self, g: StackGeometry) -> tuple[str, str]:
        """(worldbody sites, sensor elements)."""
        sites = []
        for name, past_edge, standoff, axis in (
            (FRONT, self.past_edge, self.front_standoff, -g.normal),
            (BACK, self.past_edge, -self.back_standoff, g.normal),
            (SEP, self.sep_past_edge, self.front_standoff, -g.normal),
            (SEP_NEAR, self.sep_near_past_edge, self.front_standoff, -g.normal),
        ):
            pos = self.crossing(g, past_edge) + standoff * g.normal
            x_axis = g.d
            y_axis = np.cross(axis, x_axis)
            sites.append(
                f'  <site name="{name}" pos="{" ".join(f"{v:.6g}" for v in pos)}" '
                f'xyaxes="{" ".join(f"{v:.6g}" for v in (*x_axis, *y_axis))}" size="0.001" '
                f'group="5"/>'
            )
        sensors = "\n".join(
            f'    <rangefinder name="{name}" site="{name}"/>' for name in NAMES
        )
        return "\n".join(sites), sensors

    def post(self, seed: int, timestep: float) -> Callable[[str, float, float], float]:
        def noisy(sensor: str, reading: float, time_s: float) -> float:
            if reading < 0.0 or self.noise == 0.0:
                return reading
            step = round(time_s / timestep)
            rng = np.random.default_rng([seed, 104729, zlib.crc32(sensor.encode()), step])
            return reading + float(rng.normal(0.0, self.noise))

        return noisy
