"""Creases that emerge from the physics: sharp bending under a pressing finger.

Every ``period_steps`` physics steps, an interior edge of the sheet creases when the paper
around it is folded sharp, while finger contacts on the triangles around it (those that share a
vertex with it) press with at least ``force_n`` in total, both for ``hold_s`` on end: a press,
not the knock of a sheet springing open against a finger.

"Folded sharp" is measured on those same triangles, so that it does not depend on how the mesh
meets the fold line: the largest angle between two of their normals (0 flat, 180° folded flat)
exceeds ``angle_deg``, and the edge itself takes part in the bend (its own fold angle exceeds a
third of that). Where a fold line runs along mesh edges the whole bend lies on them; where it
crosses the mesh, a zigzag of edges shares it, none of them bent as far as the fold.

A force on a triangle goes into its vertices, so those contacts press the edge's own vertices;
the rule follows the mesh at any resolution, where a fixed distance to the edge would ask for
more precision than the mesh bends with.

A creased edge keeps the angle it was pressed to, with the paper's own stiffness about it
(:mod:`paperhand.world.crease_set`): real paper keeps the set of its crease. While it is
pressed again, sharper than its set by ``sharpen_deg``, the set follows; a press never opens
it. (A crease that only lost its stiffness, as the origami paper's Bullet model removes the
bending springs along a fold line, is a free hinge: the few uncreased edges by its ends then
spring the whole flap open.) Nothing outside the world can ask for a crease.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mujoco
import numpy as np

from paperhand.world.crease_set import COEFFICIENTS, fold_angle_deg, set_coefficients


@dataclass(frozen=True)
class CreaseRule:
    angle_deg: float = 90.0
    force_n: float = 1.0
    hold_s: float = 0.05
    period_steps: int = 5
    sharpen_deg: float = 2.0
    edge_share: float = 1 / 3
    """The edge itself must be bent over this share of ``angle_deg``."""


@dataclass
class CreaseState:
    """Which edges creased, and when; the angle each is set to (degrees); which are bent and
    pressed now, since when (s of simulated time)."""

    creased_at: dict[int, float] = field(default_factory=dict)
    set_deg: dict[int, float] = field(default_factory=dict)
    pressed_since: dict[int, float] = field(default_factory=dict)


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
        self.elements = _elements(model, flex_id)
        self.around = _elements_around_edges(model, flex_id, self.edges)
        self.vert_start = model.flex_vertadr[flex_id]
        # each edge's four vertices: its ends, then each flap's far vertex (-1 on the boundary)
        self._corners = np.hstack([self.edges, self.flaps])
        if model.flex_bending.size != model.nflexedge * COEFFICIENTS:
            raise RuntimeError(
                f"mujoco {mujoco.__version__} stores flex bending in a layout the crease sets do "
                f"not know ({model.flex_bending.size} values for {model.nflexedge} edges, not "
                f"{COEFFICIENTS} each); install the version pyproject.toml names")
        self.bend_start = model.flex_bendingadr[flex_id]
        self.flat_bending = self.bending().copy()
        self._step = 0
        self._force = np.zeros(6)

    def bending(self) -> np.ndarray:
        """(edges, 17) view of this flex's bending coefficients in the model."""
        count = len(self.edges) * COEFFICIENTS
        block = self.model.flex_bending[self.bend_start : self.bend_start + count]
        return block.reshape(len(self.edges), COEFFICIENTS)

    def fold_angles_deg(self, data: mujoco.MjData) -> np.ndarray:
        """Fold angle of every interior edge (degrees, 0 = flat)."""
        x = data.flexvert_xpos[self.vert_start :]
        return fold_angle_deg(x[self._corners[self.interior]])

    def _normals(self, data: mujoco.MjData) -> np.ndarray:
        """Unit normal of every element (triangle) of this flex."""
        x = data.flexvert_xpos[self.vert_start :]
        t = self.elements
        n = np.cross(x[t[:, 1]] - x[t[:, 0]], x[t[:, 2]] - x[t[:, 0]])
        return n / np.linalg.norm(n, axis=1, keepdims=True)

    def finger_presses(self, data: mujoco.MjData, geoms: np.ndarray | None = None) -> np.ndarray:
        """Normal force of finger contacts (of ``geoms`` if given, else of every finger) on
        each element (triangle) of this flex (N)."""
        presses = np.zeros(self.model.flex_elemnum[self.flex_id])
        pressing = self._finger_ids if geoms is None else geoms
        fingers = np.isin(data.contact.geom[: data.ncon], pressing).any(axis=1)
        flex = data.contact.flex[: data.ncon]
        elems = data.contact.elem[: data.ncon]
        for i in np.flatnonzero(fingers & (flex == self.flex_id).any(axis=1)):
            elem = int(elems[i][flex[i] == self.flex_id][0])
            if elem >= 0:
                mujoco.mj_contactForce(self.model, data, i, self._force)
                presses[elem] += abs(float(self._force[0]))
        return presses

    @property
    def applied_now(self) -> bool:
        """Whether the last :meth:`after_step` applied the rule (it does every
        ``period_steps``), so that its state is of this step."""
        return self._step % self.rule.period_steps == 0

    def after_step(self, data: mujoco.MjData) -> list[int]:
        """Call after every physics step; returns the edges creased now."""
        self._step += 1
        if self._step % self.rule.period_steps:
            return []
        presses = self.finger_presses(data)
        pressed: set[int] = set()
        angle_deg = np.zeros(len(self.edges))
        if presses.sum() >= self.rule.force_n:
            angle_deg[self.interior] = self.fold_angles_deg(data)
            bent = np.flatnonzero(angle_deg > self.rule.angle_deg * self.rule.edge_share)
            pressed_bent = [int(e) for e in bent
                            if presses[self.around[e]].sum() >= self.rule.force_n]
            if pressed_bent:
                normals = self._normals(data)
                pressed = {e for e in pressed_bent
                           if _largest_angle_deg(normals[self.around[e]]) > self.rule.angle_deg}
        for edge in pressed & set(self.state.creased_at):
            if angle_deg[edge] > self.state.set_deg[edge] + self.rule.sharpen_deg:
                self._set(data, edge, float(angle_deg[edge]))
        now = float(data.time)
        since = self.state.pressed_since
        for edge in set(since) - pressed:
            del since[edge]
        new = []
        for edge in sorted(pressed - set(self.state.creased_at)):
            since.setdefault(edge, now)
            if now - since[edge] >= self.rule.hold_s - 1e-9:
                self.state.creased_at[edge] = now
                self._set(data, edge, float(angle_deg[edge]))
                new.append(edge)
        return new

    def _set(self, data: mujoco.MjData, edge: int, angle_deg: float) -> None:
        """Give ``edge`` the rest angle it has now."""
        corners = data.flexvert_xpos[self.vert_start :][self._corners[edge]]
        self.bending()[edge] = set_coefficients(self.flat_bending[edge], corners)
        self.state.set_deg[edge] = angle_deg

    def creased_edges(self) -> list[int]:
        return sorted(self.state.creased_at)


def _largest_angle_deg(normals: np.ndarray) -> float:
    """The largest angle between two of these unit normals (degrees)."""
    cos = np.clip(normals @ normals.T, -1.0, 1.0)
    return float(np.degrees(np.arccos(cos.min())))


def _elements(model: mujoco.MjModel, flex_id: int) -> np.ndarray:
    """(elements, vertices per element) vertex indices of this flex's elements."""
    start, count = model.flex_elemdataadr[flex_id], model.flex_elemnum[flex_id]
    per = int(model.flex_dim[flex_id]) + 1
    return model.flex_elem[start : start + per * count].reshape(count, per)


def _elements_around_edges(model: mujoco.MjModel, flex_id: int, edges: np.ndarray) -> np.ndarray:
    """(edges, elements) booleans: which elements share a vertex with each edge."""
    elements = _elements(model, flex_id)
    count, per = elements.shape
    touches = np.zeros((model.flex_vertnum[flex_id], count), dtype=bool)
    for slot in range(per):
        touches[elements[:, slot], np.arange(count)] = True
    return touches[edges[:, 0]] | touches[edges[:, 1]]
