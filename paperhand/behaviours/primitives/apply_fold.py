"""Press the fold flat and along its crease under impedance control, then let go."""

from __future__ import annotations

from collections.abc import Callable, Generator, Iterator

import numpy as np
from py_trees.common import Status
from pydantic import Field

from paperhand.behaviours.origami_vision import CAMERA
from paperhand.behaviours.primitives._fold import (
    DUAL_ARM,
    HOLD,
    PINCH,
    PRESS,
    SECOND_HOLD,
    FoldGeometry,
    FoldParams,
    ScriptedPrimitive,
    fold_label,
    up,
)
from paperhand.behaviours.registry import primitive
from paperhand.perception.fold_edge import fold_edge
from paperhand.perception.surface import heights_above
from paperhand.robots.interface import ImpedanceSetpoint

CONTACT_HEIGHT_M = 0.0062
"""Fingertip centre height that touches a sheet lying on the table (tip radius 6 mm)."""


class ApplyFoldParams(FoldParams):
    press_force_n: float = Field(3.0, gt=0, le=10, description="force of the pressing nail")
    pin_force_n: float = Field(3.0, gt=0, le=6, description="force of the finger pinning the layers")
    pin_mm: float = Field(36.0, gt=0, le=120, description="pin point: distance from `onto`")
    pin_spread_mm: float = Field(36.0, gt=0, le=80, description="distance between the two pins")
    anchor_first: bool = Field(True, description="the nail pins the layers while the holders "
                               "leave (else the pinch alone holds them)")
    holder_lift_mm: float = Field(
        4.0, ge=0, le=20, description="holders rise this much off the layer before sliding out"
    )
    anchor_gap_mm: float = Field(
        16.0, ge=-100, le=60, description="nail's first hold: this far beyond the pins (toward "
        "the crease; negative: toward `onto`)"
    )
    speed_mm_s: float = Field(25.0, gt=0, le=100, description="stroke speed")
    strokes: int = Field(1, ge=1, le=6, description="passes along the crease")
    crease_inset_mm: float = Field(2.0, ge=0, le=10, description="stroke this far inside the fold")
    ridge_stamps: bool = Field(True, description="stamp the loop's ridge before stroking")
    stamp_spacing_mm: float = Field(15.0, gt=2, le=100, description="between presses on the crease")
    end_margin_mm: float = Field(4.0, ge=0, le=30, description="stroke stops short of the ends")
    mass_kg: float = Field(0.5, gt=0, description="impedance mass M_d")
    damping_ns_m: float = Field(60.0, gt=0, description="impedance damping D_d")
    stiffness_n_m: float = Field(30.0, ge=0, description="impedance stiffness K_d")


@primitive("apply_fold", ApplyFoldParams, robots=DUAL_ARM, label=fold_label)
class ApplyFold(ScriptedPrimitive):
    """Press the fold flat and along its crease under impedance control, then let go.

    The layers are pinned before anything lets go, so the uncreased fold never springs open:
    with the pinching hand's arm held still, the nail holds both layers beyond the holders
    while they slide out from between the layers; two fingers of the holding hand pin the
    layers from above; the pinch opens and leaves. The nail stamps the loop's ridge along the
    crease, strokes the fold where the camera sees it, and everything lifts. The
    pins and the nail are on different arms, so the stroke never drags a pin.
    """

    max_duration_s = 90.0

    def script(self) -> Iterator[Status | None]:
        p = self.params
        geometry = self.measured_fold()
        pin = self._on_fold(geometry, p.pin_mm)
        anchored = p.anchor_first and bool(self.context.memory.get("hold"))
        if anchored:
            anchor = self._on_fold(geometry, p.pin_mm + p.anchor_gap_mm)
            self.robot.hold_wrist(PINCH, True)
            yield from self._press({PRESS: anchor}, p.pin_force_n)
        yield from self.holders_leave(geometry, p.holder_lift_mm / 1000.0)
        yield from self._pins_on_top(geometry, pin)
        yield from self._pinch_leaves(geometry)
        if anchored:
            yield from self._lift(PRESS)
            self.robot.hold_wrist(PINCH, False)
        force = yield from self._crease(geometry)
        yield from self._lift(PRESS, release=True)
        for tip in (HOLD, SECOND_HOLD):
            yield from self._lift(tip, release=True)
        self.feedback_message = f"crease pressed at {force:.2f} N"

    def _on_fold(self, geometry: FoldGeometry, from_onto_mm: float) -> np.ndarray:
        """A point on the folded layers, ``from_onto_mm`` from `onto` toward the crease."""
        along = float((geometry.onto_corner[:2] - geometry.mid) @ geometry.along)
        toward = -geometry.reach_m + from_onto_mm / 1000.0
        return geometry.point(toward, along, CONTACT_HEIGHT_M)

    def _press(
        self,
        spots: dict[str, np.ndarray],
        force_n: float,
        clearance_m: float = 0.04,
        speed_mm_s: float = 80.0,
        keep_height: bool = True,
    ) -> Iterator[None]:
        """Bring fingertips down on their ``spots`` from ``clearance_m`` above them (or from
        where they are, if higher and ``keep_height``) and press with ``force_n``."""
        for tip in spots:
            self.robot.set_impedance(tip, None)
        here = {tip: self.robot.fingertip_pose(tip).position for tip in spots}
        high = max(float(s[2]) for s in spots.values()) + clearance_m
        if keep_height:
            high = max(high, *(float(h[2]) for h in here.values()))
        yield from self.move({t: h * [1, 1, 0] + up(high) for t, h in here.items()}, speed_mm_s)
        yield from self.move({t: s * [1, 1, 0] + up(high) for t, s in spots.items()}, speed_mm_s)
        yield from self.move(spots, self.params.speed_mm_s)
        for tip in spots:
            self.robot.set_impedance(tip, self._setpoint(force_n))
        yield from self.wait(0.3)

    def _setpoint(self, force_n: float) -> ImpedanceSetpoint:
        p = self.params
        return ImpedanceSetpoint(target_force_n=force_n, mass=p.mass_kg, damping=p.damping_ns_m,
                                 stiffness=p.stiffness_n_m)

    def _lift(self, tip: str, release: bool = False) -> Iterator[None]:
        self.robot.set_impedance(tip, None)
        here = self.robot.fingertip_pose(tip).position
        yield from self.move({tip: here + up(0.04)}, 40.0, settle_s=0.1)
        if release:
            self.release(tip)

    def _pins_on_top(self, geometry: FoldGeometry, pin: np.ndarray) -> Iterator[None]:
        """Two fingers of the holding hand pin the layers from above (one point would let the
        flap turn about it)."""
        side = geometry.along * self.params.pin_spread_mm / 2000.0
        spots = {HOLD: pin + np.r_[side, 0.0002], SECOND_HOLD: pin + np.r_[-side, 0.0002]}
        yield from self._press(spots, self.params.pin_force_n)

    def _pinch_leaves(self, geometry: FoldGeometry) -> Iterator[None]:
        self.robot.set_impedance(PINCH, None)
        self.robot.set_grip(PINCH, False)
        here = self.robot.fingertip_pose(PINCH).position.copy()
        yield from self.move({PINCH: here + up(0.01)}, 20.0, settle_s=0.0)
        away = np.r_[-geometry.toward * 0.03, 0.0]
        yield from self.move({PINCH: here + away + up(0.05)}, 40.0, settle_s=0.1)
        self.release(PINCH)

    def _crease(self, geometry: FoldGeometry) -> Generator[None, None, float]:
        """Stamp the loop flat along the crease, middle first and outward, then stroke the
        crease end to end. Each stamp comes straight down on the loop's ridge, the highest
        point across the fold that the depth camera sees there: on the ridge the paper is
        level, so pressing it flattens the loop instead of pushing the sheet sideways."""
        p = self.params
        inside = -p.crease_inset_mm / 1000.0
        half = geometry.reach_m - p.end_margin_mm / 1000.0
        spacing = p.stamp_spacing_mm / 1000.0
        count = int(half // spacing)
        order = [0.0] + [sign * k * spacing for k in range(1, count + 1) for sign in (1, -1)]
        across = np.linspace(-geometry.reach_m + (p.pin_mm + 10.0) / 1000.0, 0.02, 25)
        force = 0.0
        for along in order if p.ridge_stamps else []:
            profile = [geometry.point(t, along, 0.0) for t in across]
            seen = heights_above(self.robot.camera_frame(CAMERA),
                                 np.array([q[:2] for q in profile]))
            if np.all(np.isnan(seen)):
                continue
            ridge = int(np.nanargmax(seen))
            spot = geometry.point(min(float(across[ridge]), inside), along, CONTACT_HEIGHT_M)
            travel = float(np.nanmax(seen)) + 0.02
            yield from self.move({PRESS: spot * [1, 1, 0] + up(travel)}, 80.0, settle_s=0.0)
            yield from self.move({PRESS: spot}, p.speed_mm_s, settle_s=0.0)
            self.robot.set_impedance(PRESS, self._setpoint(p.press_force_n))
            yield from self.wait(0.3)
            force = max(force, float(self.robot.fingertip_force(PRESS)[2]))
            self.robot.set_impedance(PRESS, None)
            yield from self.move({PRESS: spot + up(0.004)}, p.speed_mm_s, settle_s=0.0)
        line = self._seen_fold(geometry)
        yield from self._press({PRESS: line(0.0)}, p.press_force_n, clearance_m=0.01,
                               keep_height=False)
        for _ in range(p.strokes):
            for end in (half, -half, 0.0):
                yield from self.move({PRESS: line(end)}, p.speed_mm_s)
        return force

    def _seen_fold(self, geometry: FoldGeometry) -> Callable[[float], np.ndarray]:
        """Stroke positions along the fold as the camera sees it now (the folded sheet's
        straight edge near the crease), inset into the fold; the measured crease if unseen."""
        inset = self.params.crease_inset_mm / 1000.0
        found = fold_edge(self.robot.camera_frame(CAMERA), geometry.mid, geometry.along)
        if found is None:
            return lambda along: geometry.point(-inset, along, CONTACT_HEIGHT_M)
        point, direction = found
        inward = np.array([direction[1], -direction[0]])
        if inward @ geometry.toward > 0:
            inward = -inward
        centre = point + direction * float((geometry.mid - point) @ direction) + inward * inset
        self.context.signal("fold_seen_offset_mm", float((centre - geometry.mid) @ geometry.toward) * 1000)
        return lambda along: np.r_[centre + direction * along, geometry.table_z + CONTACT_HEIGHT_M]
