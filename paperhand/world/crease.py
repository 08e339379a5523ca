"""Creases that emerge from the physics: sharp bending under a pressing finger.

Every ``period_steps`` physics steps, an interior edge of the sheet creases when its fold angle
(0 flat, 180° folded flat) exceeds ``angle_deg`` while finger contacts within ``reach_m`` of it
press with at least ``force_n`` in total. A creased edge loses its bending stiffness for good,
as the origami paper's Bullet model removes the bending springs along a fold line. Nothing
outside the world can ask for a crease.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mujoco
import numpy as np


@dataclass(frozen=True)
class CreaseRule:
    angle_deg: float = 90.0
    force_n: float = 1.0
    reach_m: float = 0.004
    period_steps: int = 5


@dataclass
class CreaseState:
    """Which edges creased, and when (s of simulated time)."""

    creased_at: dict[int, float] = field(default_factory=dict)


class CreaseModel:
    """Applies a :class:`CreaseRule` to one flex, given the geoms that count as fingers."""

    def __init__(
        self, model: mujoco.MjModel, flex_id: int, finger_geoms: set[int], rule: CreaseRule
    ) -> None:
        self.model = model
        self.flex_id = flex_id
        self.finger_geoms = finger_geoms
        self.rule = rule
        self._finger_ids = np.array(sorted(finger_geoms))
        self.state = CreaseState()
        start, count = model.flex_edgeadr[flex_id], model.flex_edgenum[flex_id]
        self.edges = model.flex_edge[start : start + count].copy()
        self.flaps = model.flex_edgeflap[start : start + count].copy()
        self.interior = np.flatnonzero((self.flaps >= 0).all(axis=1))
        self.vert_start = model.flex_vertadr[flex_id]
        self.per_edge = model.flex_bending.size // model.flex_edge.shape[0]
        self.bend_start = start * self.per_edge
        self._step = 0
        self._force = np.zeros(6)

    def fold_angles_deg(self, data: mujoco.MjData) -> np.ndarray:
        """Fold angle of every interior edge (degrees, 0 = flat)."""
        x = data.flexvert_xpos[self.vert_start :]
        e = self.edges[self.interior]
        f = self.flaps[self.interior]
        a, b, c, d = x[e[:, 0]], x[e[:, 1]], x[f[:, 0]], x[f[:, 1]]
        axis = b - a
        axis /= np.linalg.norm(axis, axis=1, keepdims=True)
        u = (c - a) - np.sum((c - a) * axis, axis=1, keepdims=True) * axis
        v = (d - a) - np.sum((d - a) * axis, axis=1, keepdims=True) * axis
        cos = np.sum(u * v, axis=1) / (np.linalg.norm(u, axis=1) * np.linalg.norm(v, axis=1))
        return 180.0 - np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))

    def finger_presses(self, data: mujoco.MjData) -> list[tuple[np.ndarray, float]]:
        """(position, normal force) of every finger contact on this flex."""
        presses = []
        geoms = data.contact.geom[: data.ncon]
        fingers = np.isin(geoms, self._finger_ids).any(axis=1)
        on_flex = (data.contact.flex[: data.ncon] == self.flex_id).any(axis=1)
        for i in np.flatnonzero(fingers & on_flex):
            contact = data.contact[i]
            mujoco.mj_contactForce(self.model, data, i, self._force)
            presses.append((contact.pos.copy(), abs(float(self._force[0]))))
        return presses

    def after_step(self, data: mujoco.MjData) -> list[int]:
        """Call after every physics step; returns the edges creased now."""
        self._step += 1
        if self._step % self.rule.period_steps:
            return []
        presses = self.finger_presses(data)
        if not presses or sum(f for _, f in presses) < self.rule.force_n:
            return []
        angles = self.fold_angles_deg(data)
        sharp = self.interior[angles > self.rule.angle_deg]
        if sharp.size == 0:
            return []
        x = data.flexvert_xpos[self.vert_start :]
        new = []
        for edge in sharp:
            if edge in self.state.creased_at:
                continue
            p, q = x[self.edges[edge, 0]], x[self.edges[edge, 1]]
            near = sum(f for pos, f in presses if _segment_distance(pos, p, q) < self.rule.reach_m)
            if near >= self.rule.force_n:
                self.state.creased_at[int(edge)] = float(data.time)
                first = self.bend_start + edge * self.per_edge
                self.model.flex_bending[first : first + self.per_edge] = 0.0
                new.append(int(edge))
        return new

    def creased_edges(self) -> list[int]:
        return sorted(self.state.creased_at)


def _segment_distance(point: np.ndarray, p: np.ndarray, q: np.ndarray) -> float:
    d = q - p
    t = float(np.clip(np.dot(point - p, d) / np.dot(d, d), 0.0, 1.0))
    return float(np.linalg.norm(point - (p + t * d)))
