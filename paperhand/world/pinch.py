"""A fingertip pinch on the sheet's edge: the nail slipped under the edge against the pad.

MuJoCo cannot resolve a nail sliding under a 0.1 mm edge, so the pinch is modelled as what it
does, from contacts only:

| commanded | fingertip touches the sheet             | corner within reach | result          |
|-----------|-----------------------------------------|---------------------|-----------------|
| closed    | with ≥ ``min_force_n`` (contact normal) | of the contact point| catches it      |
| closed    | no, or lighter                          | —                   | waits           |
| closed    | —                                       | no                  | waits           |
| open      | —                                       | —                   | lets go         |

"Within reach" is ``edge_reach_m`` from the point where the fingertip touches the paper. A
caught corner is held by a ``connect`` equality whose anchor on the fingertip moves, over
``close_s``, from where the corner was to the point of the fingertip's surface nearest it: the
nail slides under the edge and draws the corner in against the pad, where it is held with no
offset. From then on it slips (the pinch opens) when the force the equality carries
exceeds the friction the grip holds, ``friction`` × ``grip_force_n``. Nothing else ever holds
the paper.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np


@dataclass(frozen=True)
class PinchRule:
    edge_reach_m: float = 0.012
    min_force_n: float = 0.3
    grip_force_n: float = 3.0
    friction: float = 1.0
    close_s: float = 0.3


def equality_name(fingertip: str, corner: str) -> str:
    return f"pinch_{fingertip}_{corner}"


def pinch_equalities_xml(fingertips: list[str], corner_bodies: dict[str, str]) -> str:
    """Inactive connect equalities, one per (fingertip, corner)."""
    return "".join(
        f'<connect name="{equality_name(f, c)}" body1="{body}" body2="{f}_tip_body" '
        f'anchor="0 0 0" active="false" solref="0.002 1" solimp="0.99 0.999 0.001"/>'
        for f in fingertips
        for c, body in corner_bodies.items()
    )


@dataclass(frozen=True)
class Touch:
    """Where a fingertip touches the sheet and how hard it presses (sum of normal forces)."""

    point: np.ndarray
    force_n: float


class PinchModel:
    def __init__(
        self,
        model: mujoco.MjModel,
        flex_id: int,
        corner_vertices: dict[str, int],
        tip_geoms: dict[str, int],
        rule: PinchRule,
    ) -> None:
        self.model = model
        self.rule = rule
        self.flex_id = flex_id
        self.corner_vertices = corner_vertices
        self.tip_geoms = tip_geoms
        self._eq = {
            (f, c): mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_EQUALITY, equality_name(f, c))
            for f in tip_geoms
            for c in corner_vertices
        }
        self._tip_body = {f: int(model.geom_bodyid[g]) for f, g in tip_geoms.items()}
        self._force = np.zeros(6)
        self.closed: set[str] = set()
        self.holding: dict[str, str] = {}
        self._closing: dict[str, tuple[float, np.ndarray, np.ndarray]] = {}
        self.events: list[tuple[float, str, str]] = []

    def carried_to(self, model: mujoco.MjModel, corner_vertices: dict[str, int]) -> PinchModel:
        """The same pinch, holding what it holds, in a model whose sheet has a new mesh (its
        equalities' anchors carry over with the model's ``eq_data``)."""
        pinch = PinchModel(model, self.flex_id, corner_vertices, self.tip_geoms, self.rule)
        pinch.closed, pinch.holding = set(self.closed), dict(self.holding)
        pinch._closing, pinch.events = dict(self._closing), list(self.events)
        return pinch

    def command(self, fingertip: str, closed: bool, data: mujoco.MjData) -> None:
        if closed:
            self.closed.add(fingertip)
            self._try_catch(fingertip, data)
        else:
            self.closed.discard(fingertip)
            self._open(fingertip, data, "released")

    def after_step(self, data: mujoco.MjData) -> None:
        for fingertip in list(self.closed):
            if fingertip not in self.holding:
                self._try_catch(fingertip, data)
            elif fingertip in self._closing:
                self._draw_in(fingertip, data)
            elif self.carried_force(fingertip, data) > self.rule.friction * self.rule.grip_force_n:
                self._open(fingertip, data, "slipped")
                self.closed.discard(fingertip)

    def touch(self, fingertip: str, data: mujoco.MjData) -> Touch | None:
        """The fingertip's contacts with the sheet: their force-weighted point and total
        normal force, or None where it does not touch the sheet."""
        geom = self.tip_geoms[fingertip]
        n = data.ncon
        mine = (data.contact.geom[:n] == geom).any(axis=1)
        on_sheet = (data.contact.flex[:n] == self.flex_id).any(axis=1)
        total, point = 0.0, np.zeros(3)
        for i in np.flatnonzero(mine & on_sheet):
            mujoco.mj_contactForce(self.model, data, int(i), self._force)
            normal = abs(float(self._force[0]))
            total += normal
            point += normal * data.contact.pos[i]
        if total <= 0.0:
            return None
        return Touch(point / total, total)

    def _try_catch(self, fingertip: str, data: mujoco.MjData) -> None:
        touch = self.touch(fingertip, data)
        if touch is None or touch.force_n < self.rule.min_force_n:
            return
        corner, gap = min(
            ((c, float(np.linalg.norm(data.flexvert_xpos[v] - touch.point)))
             for c, v in self.corner_vertices.items()),
            key=lambda item: item[1],
        )
        if gap > self.rule.edge_reach_m:
            return
        body = self._tip_body[fingertip]
        centre = data.xpos[body]
        radius = float(self.model.geom_size[self.tip_geoms[fingertip], 0])
        corner_at = data.flexvert_xpos[self.corner_vertices[corner]]
        direction = corner_at - centre
        direction /= max(float(np.linalg.norm(direction)), 1e-9)
        rotation = data.xmat[body].reshape(3, 3)
        pad = rotation.T @ (direction * radius)
        now = rotation.T @ (corner_at - centre)
        eq = self._eq[(fingertip, corner)]
        self.model.eq_data[eq, 0:3] = 0.0
        self.model.eq_data[eq, 3:6] = now
        data.eq_active[eq] = 1
        self._closing[fingertip] = (float(data.time), now, pad)
        self.holding[fingertip] = corner
        self.events.append((float(data.time), fingertip, f"caught {corner} {gap * 1000:.1f} mm"))

    def _draw_in(self, fingertip: str, data: mujoco.MjData) -> None:
        start, now, pad = self._closing[fingertip]
        done = min(1.0, (float(data.time) - start) / max(self.rule.close_s, 1e-9))
        eq = self._eq[(fingertip, self.holding[fingertip])]
        self.model.eq_data[eq, 3:6] = now + (pad - now) * done
        if done >= 1.0:
            del self._closing[fingertip]

    def _open(self, fingertip: str, data: mujoco.MjData, why: str) -> None:
        self._closing.pop(fingertip, None)
        corner = self.holding.pop(fingertip, None)
        if corner is not None:
            data.eq_active[self._eq[(fingertip, corner)]] = 0
            self.events.append((float(data.time), fingertip, f"{why} {corner}"))

    def carried_force(self, fingertip: str, data: mujoco.MjData) -> float:
        """Force (N) that the held corner's equality carries; 0 when nothing is held."""
        if fingertip not in self.holding:
            return 0.0
        eq = self._eq[(fingertip, self.holding[fingertip])]
        rows = np.flatnonzero(
            (data.efc_type == mujoco.mjtConstraint.mjCNSTR_EQUALITY) & (data.efc_id == eq)
        )
        return float(np.linalg.norm(data.efc_force[rows])) if rows.size else 0.0
