"""What the fold primitives share: their parameters, the fold's geometry seen by the camera,
and a scripted-primitive base whose ``script()`` generator yields once per tick.

The crease of a valley fold that brings ``bring`` onto ``onto`` is their perpendicular
bisector, so a primitive derives it from the two points instead of taking it as input. The
geometry comes from the corner markers (vision), never from the world: ``memory["fold"]``.
Finger roles on the dual-arm robot: ``m2`` pinches the moving corner, ``g1`` (the other arm)
holds the fixed part, ``m1`` presses the crease with its nail.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np
from py_trees.common import Status
from pydantic import Field, ValidationInfo, model_validator

from paperhand.behaviours.base import Primitive
from paperhand.behaviours.origami_vision import look
from paperhand.behaviours.registry import PointName
from paperhand.params import Params
from paperhand.perception.corners import CornerEstimate
from paperhand.sheet import MARKER_SIDE_MM, SheetSpec

DUAL_ARM = ("dual-arm",)
MARKER_INSET_M = MARKER_SIDE_MM / 2000.0
"""A corner marker's centroid lies this far inside its corner along both edges."""
PINCH, HOLD, PRESS = "m2", "g1", "m1"
SECOND_HOLD = "g2"
"""With a holding spread, the holding hand's second finger holds beside ``HOLD``."""
CORNER_HOLD = "g3"
"""The holding hand's third finger, which ``apply_fold`` uses to pin the flap's corner."""
ARM_OF = {PINCH: "left_arm", PRESS: "left_arm", HOLD: "right_arm", SECOND_HOLD: "right_arm",
          CORNER_HOLD: "right_arm"}
"""The joint group of the arm that carries each finger: its sliders' positions are where the
hand is."""


class FoldParams(Params):
    bring: PointName = Field(description="the point (corner) that the fold moves")
    onto: PointName = Field(description="the point it must land on")

    @model_validator(mode="after")
    def _foldable(self, info: ValidationInfo) -> FoldParams:
        if self.bring == self.onto:
            raise ValueError(f"cannot fold {self.bring} onto itself: the crease is undefined")
        sheet = (info.context or {}).get("sheet")
        if isinstance(sheet, SheetSpec):
            if sheet.points.get(self.bring) == sheet.points.get(self.onto) is not None:
                raise ValueError(f"{self.bring} and {self.onto} are the same point of the sheet: "
                                 "the crease is undefined")
            w, h = sheet.size_mm
            for name in (self.bring, self.onto):
                x, y = sheet.points.get(name, (0.0, 0.0))
                if not (0.0 <= x <= w and 0.0 <= y <= h):
                    raise ValueError(f"{name} lies outside the sheet: no flat fold brings it there")
        return self


def up(height_m: float) -> np.ndarray:
    """A vertical offset."""
    return np.array([0.0, 0.0, height_m])


def fold_label(params: FoldParams) -> str:
    return f"{params.bring}→{params.onto}"


@dataclass(frozen=True)
class FoldGeometry:
    """The fold in the robot frame: crease through ``mid`` along ``along``; ``toward`` points
    from the crease to the moving side; ``reach_m`` is the corner's distance to the crease."""

    mid: np.ndarray
    toward: np.ndarray
    along: np.ndarray
    reach_m: float
    bring_corner: np.ndarray
    onto_corner: np.ndarray
    onto_marker: np.ndarray
    table_z: float
    outline: np.ndarray
    """The sheet's corners (k×2, m) in order around it, as first measured."""

    @property
    def wrist_yaw(self) -> float:
        """Wrist yaw (rad) that squares both hands to the fold, as they take hold of it."""
        return float(np.arctan2(self.toward[0], -self.toward[1]))

    def onto_corner_at(self, marker: np.ndarray) -> np.ndarray:
        """The `onto` corner from a (re)measured `onto` marker, offset as first measured."""
        return marker + np.r_[self.onto_corner[:2] - self.onto_marker[:2], 0.0]

    def exit_direction(self, position: np.ndarray) -> tuple[np.ndarray, float]:
        """The outward normal of the sheet edge nearest ``position`` and the distance to it:
        the way out for a finger caught between two layers."""
        best: tuple[np.ndarray, float] = (-self.toward, np.inf)
        for a, normal in self._outline_edges():
            distance = float((a - position[:2]) @ normal)
            if 0 <= distance < best[1]:
                best = (normal, distance)
        return best

    def way_out(self, position: np.ndarray) -> np.ndarray:
        """How a finger gets out from between the two layers: straight across the sheet edge
        nearest it, 15 mm past it. Not along the loop's hollow to the crease's end, even from
        beside the crease: where the loop's ends curl in, a finger there drags the bottom
        layer out from under the flap."""
        normal, distance = self.exit_direction(position)
        return np.r_[normal * (distance + 0.015), 0.0]

    def leaving_distance(self, position: np.ndarray, direction: np.ndarray) -> float:
        """How far ``position`` must go along the unit ``direction`` (table plane) to leave the
        sheet's outline (0 where it is outside already)."""
        exits = [float((a - position[:2]) @ normal) / float(normal @ direction)
                 for a, normal in self._outline_edges() if normal @ direction > 1e-9]
        return max(0.0, min(exits, default=0.0))

    def _outline_edges(self) -> list[tuple[np.ndarray, np.ndarray]]:
        """Each edge of the measured outline: a corner on it and its outward unit normal."""
        centre = self.outline.mean(axis=0)
        edges = []
        for a, b in zip(self.outline, np.roll(self.outline, -1, axis=0), strict=True):
            edge = (b - a) / np.linalg.norm(b - a)
            normal = np.array([edge[1], -edge[0]])
            edges.append((a, normal if normal @ (a - centre) >= 0 else -normal))
        return edges

    def point(self, toward_m: float, along_m: float, height_m: float) -> np.ndarray:
        p = self.mid + toward_m * self.toward + along_m * self.along
        return np.array([p[0], p[1], self.table_z + height_m])


def corner_from_marker(marker: np.ndarray, centre: np.ndarray) -> np.ndarray:
    """A sheet corner from its marker centroid: √2 × inset further out from the centre."""
    out = marker[:2] - centre[:2]
    out /= np.linalg.norm(out)
    return np.r_[marker[:2] + out * MARKER_INSET_M * np.sqrt(2), marker[2]]


def fold_geometry(seen: dict[str, CornerEstimate], bring: str, onto: str) -> FoldGeometry:
    centre = np.mean([e.position for e in seen.values()], axis=0)
    b = corner_from_marker(seen[bring].position, centre)
    o = corner_from_marker(seen[onto].position, centre)
    mid = (seen[bring].position[:2] + seen[onto].position[:2]) / 2
    toward = (b[:2] - o[:2]) / np.linalg.norm(b[:2] - o[:2])
    along = np.array([-toward[1], toward[0]])
    table_z = float(np.median([e.position[2] for e in seen.values()])) - 0.0002
    reach = float((b[:2] - mid) @ toward)
    corners = [corner_from_marker(e.position, centre)[:2] for e in seen.values()]
    order = np.argsort([np.arctan2(*(c - centre[:2])[::-1]) for c in corners])
    outline = np.array([corners[i] for i in order])
    return FoldGeometry(mid, toward, along, reach, b, o, seen[onto].position, table_z, outline)


class FoldNotMeasured(Exception):
    """A fold primitive ran before ``initial_positioning`` measured the fold."""


class ScriptedPrimitive(Primitive):
    """A primitive written as a generator: each ``yield`` waits one tick (one decision)."""

    def start(self) -> None:
        self._script = self.script()

    def step(self) -> Status:
        try:
            outcome = next(self._script)
        except StopIteration:
            return self.succeed(self.feedback_message)
        except FoldNotMeasured as missing:
            return self.fail(str(missing))
        return outcome if isinstance(outcome, Status) else Status.RUNNING

    def script(self) -> Iterator[Status | None]:
        raise NotImplementedError

    def look(self) -> dict[str, CornerEstimate]:
        return look(self.context)

    def geometry(self) -> FoldGeometry | None:
        found = self.context.memory.get("fold")
        return found if isinstance(found, FoldGeometry) else None

    def measured_fold(self) -> FoldGeometry:
        """The fold that ``initial_positioning`` measured; the primitive fails without one."""
        found = self.geometry()
        if found is None:
            raise FoldNotMeasured("no fold measured; run initial_positioning first")
        return found

    def move(
        self, tips: dict[str, np.ndarray], speed_mm_s: float, settle_s: float = 0.05
    ) -> Iterator[None]:
        """Straight-line Cartesian moves of several fingertips at once, at a bounded speed."""
        starts = {t: self._commanded(t) for t in tips}
        length = max(float(np.linalg.norm(tips[t] - starts[t])) for t in tips)
        duration = length / (speed_mm_s / 1000.0) + 1e-9
        t0 = self.now
        while True:
            s = min((self.now - t0) / duration, 1.0)
            for tip, goal in tips.items():
                self._command(tip, starts[tip] + (goal - starts[tip]) * s)
            if s >= 1.0:
                break
            yield None
        yield from self.wait(settle_s)

    def holders_leave(self, geometry: FoldGeometry, lift_m: float) -> Iterator[None]:
        """The holding fingers leave from between the layers (:meth:`slide_out`); the fold
        has no holder under it afterwards."""
        holders = list(self.context.memory.get("hold", {}))
        if not holders:
            return
        yield from self.slide_out(geometry, holders, lift_m)
        self.context.memory["hold"] = {}

    def slide_out(self, geometry: FoldGeometry, tips: list[str], lift_m: float) -> Iterator[None]:
        """The fingertips rise ``lift_m`` off the layer under them, each slides out across the
        sheet edge nearest it (:meth:`FoldGeometry.way_out`), from between the layers if it is
        there, and they go up."""
        here = {t: self.robot.fingertip_pose(t).position.copy() for t in tips}
        for tip in tips:
            self.robot.set_impedance(tip, None)
        out = {t: h + geometry.way_out(h) for t, h in here.items()}
        yield from self.move({t: h + up(lift_m) for t, h in here.items()}, 10.0, settle_s=0.0)
        yield from self.move({t: o + up(lift_m) for t, o in out.items()}, 20.0, 0.0)
        yield from self.move({t: o + up(0.04) for t, o in out.items()}, 40.0, 0.0)

    def wait(self, seconds: float) -> Iterator[None]:
        t0 = self.now
        while self.now - t0 < seconds:
            yield None

    def release(self, tip: str) -> None:
        """End Cartesian control of a fingertip and forget its commanded position."""
        self.robot.release_fingertip(tip)
        self.context.memory.get("tip_targets", {}).pop(tip, None)

    def _commanded(self, tip: str) -> np.ndarray:
        memory = self.context.memory.setdefault("tip_targets", {})
        if tip not in memory:
            memory[tip] = self.robot.fingertip_pose(tip).position.copy()
        return memory[tip].copy()

    def _command(self, tip: str, position: np.ndarray) -> None:
        self.context.memory.setdefault("tip_targets", {})[tip] = position.copy()
        self.robot.set_fingertip_target(tip, position)
