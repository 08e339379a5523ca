"""The laser thickness gauge of Senoo et al. §6.2: two reflective laser displacement sensors
facing each other across the fed cards, past the stack's leading edge.

Each is a MuJoCo ``rangefinder`` on a site of the world body (so its ray ignores the case and
sees cards and fingers only), looking along the cards' normal; the front one from in front of
the top card's face, the back one from behind the stack's back face, both where the beams
cross the card plane ``past_edge`` beyond the top card's rest leading edge, ``height`` up the
cards (between the fingers' plane and the case's upper wall). With nothing between them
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


@dataclass(frozen=True)
class LaserRig:
    past_edge: float
    """Where the beams cross the card plane, beyond the top card's rest leading edge (m)."""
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

    def crossing(self, g: StackGeometry) -> np.ndarray:
        along = g.leading_d + self.past_edge
        offset = g.front_offset
        n = (offset - self.height * np.sin(g.lean)) / np.cos(g.lean)
        return along * g.d + n * g.n + np.array([0.0, 0.0, self.height])

    def xml(self, g: StackGeometry) -> tuple[str, str]:
        """(worldbody sites, sensor elements)."""
        on_face = self.crossing(g)
        sites = []
        for name, standoff, axis in (
            (FRONT, self.front_standoff, -g.normal),
            (BACK, -self.back_standoff, g.normal),
        ):
            pos = on_face + standoff * g.normal
            x_axis = g.d
            y_axis = np.cross(axis, x_axis)
            sites.append(
                f'  <site name="{name}" pos="{" ".join(f"{v:.6g}" for v in pos)}" '
                f'xyaxes="{" ".join(f"{v:.6g}" for v in (*x_axis, *y_axis))}" size="0.001" '
                f'group="5"/>'
            )
        sensors = "\n".join(
            f'    <rangefinder name="{name}" site="{name}"/>' for name in (FRONT, BACK)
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
