"""Ground truth of the card stack, for metrics and tests only (never seen by behaviours).

A card is *out* once its rear edge has passed the leading edge of every card still in the
stack, or it has dropped off the case floor. Cards that come out within ``bundle_window_s``
of each other left together: a bundle of one is a single separation, a larger one a double
feed. The watchdog stops a run when a card is ejected from the scene or tunnels through the
case wall.
"""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np

from paperhand.world.card_stack_scene import StackGeometry


class StackTruth:
    bundle_window_s = 0.25

    def __init__(self, model: mujoco.MjModel, geometry: StackGeometry, x_thd_mm: float) -> None:
        self.g = geometry
        self.bodies = np.array([model.body(f"card{i}").id for i in range(geometry.count)])
        self.x_thd = geometry.rest_rear_d(0) + x_thd_mm / 1000.0
        self.out_at: dict[int, float] = {}
        self.max_past_thd = 0
        self.wall_offset = geometry.back_offset

    def _rear_and_lead(self, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        centre = data.xpos[self.bodies]
        axis = data.xmat[self.bodies].reshape(-1, 3, 3)[:, :, 0]
        half = 0.5 * self.g.length * axis
        ends = np.stack([(centre - half) @ self.g.d, (centre + half) @ self.g.d], axis=1)
        return ends.min(axis=1), ends.max(axis=1)

    def watch(self, model: mujoco.MjModel, data: mujoco.MjData) -> str | None:
        centre = data.xpos[self.bodies]
        far = np.abs(centre[:, :2]).max(axis=1) > 0.45
        if far.any() or (centre[:, 2] < -0.15).any() or (centre[:, 2] > 0.3).any():
            k = int(np.argmax(far | (centre[:, 2] < -0.15) | (centre[:, 2] > 0.3)))
            return f"card {k} ejected from the scene (at {np.round(centre[k], 3).tolist()} m)"
        rear, lead = self._rear_and_lead(data)
        inside = np.array([i not in self.out_at for i in range(self.g.count)])
        offsets = centre @ self.g.normal
        through = inside & (offsets < self.wall_offset - 0.003) & (centre[:, 2] > 0.0)
        if through.any():
            return f"card {int(np.argmax(through))} tunnelled through the case wall"
        crossed = self._crossed(data, rear, lead, inside)
        if crossed:
            return crossed
        if inside.any():
            for i in np.flatnonzero(inside):
                others = inside.copy()
                others[i] = False
                edge = lead[others].max() if others.any() else -np.inf
                if rear[i] > edge + 5e-4 or centre[i, 2] < -0.01:
                    self.out_at[int(i)] = float(data.time)
        inside = np.array([i not in self.out_at for i in range(self.g.count)])
        past = int(np.count_nonzero(inside & (rear > self.x_thd)))
        self.max_past_thd = max(self.max_past_thd, past)
        return None

    def _crossed(
        self, data: mujoco.MjData, rear: np.ndarray, lead: np.ndarray, inside: np.ndarray
    ) -> str | None:
        """A card wholly in front of one it started behind, where both overlap: it tunnelled.

        (Touching cards sit one thickness apart; soft contacts let them sink up to ~0.3 mm
        into each other, so only a full swap counts.)"""
        centre = data.xpos[self.bodies]
        normal = data.xmat[self.bodies].reshape(-1, 3, 3)[:, :, 1]
        for gap in (1, 2):
            for i in range(self.g.count - gap):
                j = i + gap
                if not (inside[i] and inside[j]):
                    continue
                low, high = max(rear[i], rear[j]), min(lead[i], lead[j])
                if high - low < 0.01:
                    continue
                probe = 0.5 * (low + high) * self.g.d + np.array([0.0, 0.0, 0.5 * self.g.height])
                depth_i = self._plane_n(probe, centre[i], normal[i])
                depth_j = self._plane_n(probe, centre[j], normal[j])
                if depth_j > depth_i + self.g.thickness:
                    return f"card {j} tunnelled through card {i}"
        return None

    def _plane_n(self, probe: np.ndarray, centre: np.ndarray, normal: np.ndarray) -> float:
        """Where a card's plane crosses the line through ``probe`` along n."""
        return float((centre - probe) @ normal / (self.g.n @ normal))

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
