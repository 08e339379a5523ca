"""Ground truth of the card stack, for metrics and tests only (never seen by behaviours).

A card is *out* once its rear edge has passed the leading edge of every card still in the
stack, or it has dropped off the case floor: its centre has sunk ``drop_m`` while past the
floor's end (it tips into the bin; the camera may see its marker leave the view while it
falls), or is below the floor's top face. A card knocked off the face that tips back on the
floor also sinks (6 mm at 45°) but stays in the case, and may stand up in the stack again.
Cards that come out within ``bundle_window_s`` of each other left together: a bundle of one
is a single separation, a larger one a double feed. The watchdog stops a run when a card is
ejected from the scene or tunnels through the case wall.
"""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np

from paperhand.world.card_stack_scene import FLOOR_TOP_Z, StackGeometry


class StackTruth:
    bundle_window_s = 0.25
    drop_m = 0.005

    def __init__(self, model: mujoco.MjModel, geometry: StackGeometry, x_thd_mm: float) -> None:
        self.g = geometry
        self.bodies = np.array([model.body(f"card{i}").id for i in range(geometry.count)])
        self.x_thd = geometry.rest_rear_d(0) + x_thd_mm / 1000.0
        self.out_at: dict[int, float] = {}
        self.max_past_thd = 0
        self.wall_offset = geometry.back_offset
        self.sunk_z = float(geometry.card_centre(0)[2]) - self.drop_m
        self.floor_end = geometry.leading_d + geometry.floor_overhang
        follower = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, "follower")
        self._follower_qpos = int(model.jnt_qposadr[follower]) if follower >= 0 else None
        self._d, self._n, self._normal = geometry.d, geometry.n, geometry.normal
        count = geometry.count
        # card pairs one and two apart, in the order the tunnelling check reports them
        self._pair_i = np.array([i for gap in (1, 2) for i in range(count - gap)], dtype=int)
        self._pair_j = np.array([i + gap for gap in (1, 2) for i in range(count - gap)], dtype=int)
        self._probe_z = np.array([0.0, 0.0, 0.5 * geometry.height])

    def _rear_and_lead(self, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        return self._ends(data.xpos[self.bodies], data.xmat[self.bodies])

    def _ends(self, centre: np.ndarray, xmat: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Each card's rear and leading edge along d (``xmat``: rows of 9, card axis first)."""
        along = centre @ self._d
        half = 0.5 * self.g.length * np.abs(xmat[:, 0:9:3] @ self._d)
        return along - half, along + half

    def _inside(self) -> np.ndarray:
        inside = np.ones(self.g.count, dtype=bool)
        inside[list(self.out_at)] = False
        return inside

    def watch(self, model: mujoco.MjModel, data: mujoco.MjData) -> str | None:
        centre = data.xpos[self.bodies]
        z = centre[:, 2]
        ejected = (np.abs(centre[:, :2]) > 0.45).any(axis=1) | (z < -0.15) | (z > 0.3)
        if ejected.any():
            k = int(np.argmax(ejected))
            return f"card {k} ejected from the scene (at {np.round(centre[k], 3).tolist()} m)"
        xmat = data.xmat[self.bodies]
        rear, lead = self._ends(centre, xmat)
        inside = self._inside()
        offsets = centre @ self._normal
        wall = self.wall_offset
        if self._follower_qpos is not None:
            wall += float(data.qpos[self._follower_qpos])
        through = inside & (offsets < wall - 0.003) & (centre[:, 2] > 0.0)
        if through.any():
            return f"card {int(np.argmax(through))} tunnelled through the case wall"
        crossed = self._crossed(centre, xmat, rear, lead, inside)
        if crossed:
            return crossed
        for i in np.flatnonzero(inside & self._leaving(rear, lead, inside, centre)):
            self.out_at[int(i)] = float(data.time)
        inside = self._inside()
        past = int(np.count_nonzero(inside & (rear > self.x_thd)))
        self.max_past_thd = max(self.max_past_thd, past)
        return None

    def _leaving(
        self, rear: np.ndarray, lead: np.ndarray, inside: np.ndarray, centre: np.ndarray
    ) -> np.ndarray:
        """Cards whose rear edge passed the leading edge of every other card still inside,
        or that dropped off the floor. The last card in the case has no other card to pass:
        it is out only once it drops."""
        leads = np.where(inside, lead, -np.inf)
        order = np.argsort(leads)
        first = leads[order[-1]] if len(leads) else np.inf
        second = leads[order[-2]] if np.count_nonzero(inside) > 1 else np.inf
        edge = np.full(len(leads), first)
        if len(leads):
            edge[order[-1]] = second
        height = centre[:, 2]
        tipping_off = (height < self.sunk_z) & (centre @ self._d > self.floor_end)
        return (rear > edge + 5e-4) | tipping_off | (height < FLOOR_TOP_Z)

    def _crossed(
        self,
        centre: np.ndarray,
        xmat: np.ndarray,
        rear: np.ndarray,
        lead: np.ndarray,
        inside: np.ndarray,
    ) -> str | None:
        """A card wholly in front of one it started behind, where both overlap: it tunnelled.

        (Touching cards sit one thickness apart; soft contacts let them sink up to ~0.3 mm
        into each other, so only a full swap counts.) Pairs one and two apart are checked:
        at a probe halfway along their overlap, where each card's plane crosses the line
        along n."""
        i, j = self._pair_i, self._pair_j
        low, high = np.maximum(rear[i], rear[j]), np.minimum(lead[i], lead[j])
        checked = inside[i] & inside[j] & (high - low >= 0.01)
        if not checked.any():
            return None
        i, j = i[checked], j[checked]
        probe_d = 0.5 * (low[checked] + high[checked])
        both = np.concatenate([i, j])
        normal = xmat[both][:, 1:9:3]
        probe = np.concatenate([probe_d, probe_d])[:, None] * self._d + self._probe_z
        depth = ((centre[both] - probe) * normal).sum(axis=1) / (normal @ self._n)
        swapped = depth[len(i):] > depth[: len(i)] + self.g.thickness
        if swapped.any():
            k = int(np.argmax(swapped))
            return f"card {int(j[k])} tunnelled through card {int(i[k])}"
        return None

    def bundles(self) -> list[list[int]]:
        events = sorted(self.out_at.items(), key=lambda kv: kv[1])
        groups: list[list[int]] = []
        last = -np.inf
        for card, t in events:
            if groups and t - last <= self.bundle_window_s:
                groups[-1].append(card)
            else:
                groups.append([card])
            last = t
        return groups

    def metrics(self, data: mujoco.MjData) -> dict[str, Any]:
        bundles = self.bundles()
        singles = [b for b in bundles if len(b) == 1]
        doubles = [b for b in bundles if len(b) > 1]
        return {
            "sheets_separated": len(singles),
            "double_feeds": len(doubles),
            "cards_out": len(self.out_at),
            "cards_remaining": self.g.count - len(self.out_at),
            "max_sheets_fed_at_once": self.max_past_thd,
            "separation_times_s": [round(self.out_at[b[0]], 3) for b in bundles],
            "bundles": bundles,
        }
