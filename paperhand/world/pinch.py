"""A fingertip pinch on the sheet's edge: the nail slipped under the edge against the pad.

MuJoCo cannot resolve a nail sliding under a 0.1 mm edge, so the pinch is modelled as what it
does: while a pinch is commanded closed and the fingertip presses the sheet within
``edge_reach_m`` of a corner with at least ``min_force_n``, a ``connect`` equality holds that
corner to the fingertip. It slips (opens) when the force it carries exceeds the friction it
can hold, ``friction`` × ``grip_force_n``. Nothing else ever holds the paper.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import mujoco
import numpy as np


@dataclass(frozen=True)
class PinchRule:
    edge_reach_m: float = 0.012
    min_force_n: float = 0.3
    grip_force_n: float = 3.0
    friction: float = 1.0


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


class PinchModel:
    def __init__(
        self,
        model: mujoco.MjModel,
        corner_vertices: dict[str, int],
        fingertips: list[str],
        rule: PinchRule,
        pressing_force: Callable[[str], float],
    ) -> None:
        self.model = model
        self.rule = rule
        self.corner_vertices = corner_vertices
        self._pressing = pressing_force
        self._eq = {
            (f, c): mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_EQUALITY, equality_name(f, c))
            for f in fingertips
            for c in corner_vertices
        }
        self._tip_body = {
            f: mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, f"{f}_tip_body")
            for f in fingertips
        }
        self.closed: set[str] = set()
        self.holding: dict[str, str] = {}
        self.events: list[tuple[float, str, str]] = []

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
            elif self._carried_force(fingertip, data) > self.rule.friction * self.rule.grip_force_n:
                self._open(fingertip, data, "slipped")
                self.closed.discard(fingertip)

    def _try_catch(self, fingertip: str, data: mujoco.MjData) -> None:
        if self._pressing(fingertip) < self.rule.min_force_n:
            return
        tip = data.xpos[self._tip_body[fingertip]]
        best, distance = None, np.inf
        for corner, vertex in self.corner_vertices.items():
            gap = float(np.linalg.norm(data.flexvert_xpos[vertex] - tip))
            if gap < distance:
                best, distance = corner, gap
        if best is None or distance > self.rule.edge_reach_m + 0.006:
            return
        eq = self._eq[(fingertip, best)]
        rotation = data.xmat[self._tip_body[fingertip]].reshape(3, 3)
        local = rotation.T @ (data.flexvert_xpos[self.corner_vertices[best]] - tip)
        self.model.eq_data[eq, 0:3] = 0.0
        self.model.eq_data[eq, 3:6] = local
        data.eq_active[eq] = 1
        self.holding[fingertip] = best
        self.events.append((float(data.time), fingertip, f"caught {best}"))

    def _open(self, fingertip: str, data: mujoco.MjData, why: str) -> None:
        corner = self.holding.pop(fingertip, None)
        if corner is not None:
            data.eq_active[self._eq[(fingertip, corner)]] = 0
            self.events.append((float(data.time), fingertip, f"{why} {corner}"))

    def _carried_force(self, fingertip: str, data: mujoco.MjData) -> float:
        eq = self._eq[(fingertip, self.holding[fingertip])]
        rows = np.flatnonzero(
            (data.efc_type == mujoco.mjtConstraint.mjCNSTR_EQUALITY) & (data.efc_id == eq)
        )
        return float(np.linalg.norm(data.efc_force[rows])) if rows.size else 0.0
