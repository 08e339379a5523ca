"""Press the fold flat and along its crease under impedance control, then let go."""

from __future__ import annotations

from collections.abc import Generator, Iterator

import numpy as np
from py_trees.common import Status
from pydantic import Field

from paperhand.behaviours.origami_vision import CAMERA
from paperhand.behaviours.primitives._fold import (
    ARM_OF,
    CORNER_HOLD,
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
from paperhand.perception.fold_edge import outer_edge
from paperhand.perception.surface import heights_above
from paperhand.robots.interface import ImpedanceSetpoint

CONTACT_HEIGHT_M = 0.0062
"""Fingertip centre height that touches a sheet lying on the table (tip radius 6 mm)."""
FOLD_HEIGHT_MAX_M = 0.06
"""A fold of the 15 cm sheet stands at most 45 mm high (measured); anything the depth camera
sees higher over the fold is a finger or a hand."""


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
    corner_pin_mm: float = Field(
        0.0, ge=0, le=40, description="the holding hand's third finger pins the flap this far "
        "from `onto` while the nail sweeps (0: no corner pin, the corner beyond the pins is free; "
        "10 keeps it down, but has not been shown to fold better, see docs/origami.md)"
    )
    reseat_pins: bool = Field(True, description="after the first sweep, each pin in turn "
                              "leaves as a holder does and comes down on the flap again")
    corner_sweep_mm: float = Field(
        6.0, ge=0, le=30, description="before letting go, the nail sweeps the flap from beside "
        "the pins out to this far from `onto`, laying the corner on its target (0: no sweep)"
    )
    anchor_gap_mm: float = Field(
        -20.0, ge=-100, le=60, description="nail's first hold: this far beyond the pins (toward "
        "the crease; negative: toward `onto`, by the pinch, where the held wrist reaches)"
    )
    speed_mm_s: float = Field(50.0, gt=0, le=100, description="speed of sweeps and strokes")
    travel_speed_mm_s: float = Field(
        120.0, gt=0, le=200, description="speed of the nail's and pins' moves clear of the "
        "paper: lifts, travel over the fold, approaches down to 5-10 mm above it (the seed's "
        "arm speed, 0.12 m/s)"
    )
    strokes: int = Field(
        2, ge=0, le=6,
        description="passes along the crease after the sweeps, each from its middle out to both ends",
    )
    crease_inset_mm: float = Field(
        2.0, ge=0, le=10, description="strokes press this far inside the sheet's outer edge"
    )
    track_ahead_mm: float = Field(
        10.0, ge=0, le=40, description="strokes look for the sheet's edge this far ahead"
    )
    track_step_mm: float = Field(
        5.0, gt=0, le=40, description="strokes look again after each step this long"
    )
    sweep_spacing_mm: float = Field(
        30.0, gt=2, le=100, description="sweeps cross the crease at most this far apart"
    )
    nose_inset_mm: float = Field(
        3.0, ge=0, le=30, description="sweeps end this far inside the fold's outer edge, its nose"
    )
    nose_height_mm: float = Field(
        4.0, gt=0, le=30, description="the nose: the outermost point across the fold standing "
        "this high above the table"
    )
    hold_at_nose_s: float = Field(0.3, gt=0, le=5, description="press at the end of each sweep")
    end_margin_mm: float = Field(
        4.0, ge=0, le=30, description="sweeps and strokes stay this far inside the crease's ends"
    )
    mass_kg: float = Field(0.5, gt=0, description="impedance mass M_d")
    damping_ns_m: float = Field(60.0, gt=0, description="impedance damping D_d")
    stiffness_n_m: float = Field(30.0, ge=0, description="impedance stiffness K_d")


@primitive("apply_fold", ApplyFoldParams, robots=DUAL_ARM, label=fold_label)
class ApplyFold(ScriptedPrimitive):
    """Press the fold flat and along its crease under impedance control, then let go.

    The layers are pinned before anything lets go, so the uncreased fold never springs open:
    with the pinching hand's arm held still, the nail holds both layers beyond the holders
    while they slide out from between the layers; two fingers of the holding hand pin the
    layers from above; the pinch opens and leaves; the nail lifts (with ``corner_pin_mm``, the
    holding hand's third finger then pins the flap by its corner: :meth:`_corner_pin`). Then
    the nail sweeps the loop into the crease, middle first and outward (:meth:`_sweep`; after
    the first sweep the pins are seated again, :meth:`_reseat_pins`), strokes the fold where
    the camera sees it from the middle out (:meth:`_strokes`), lays the flap's corner down
    (:meth:`_corner_sweep`) and lets go, the pins before the nail (:meth:`_let_go`). The pins
    and the nail are on different arms, so no sweep or stroke drags a pin.
    """

    max_duration_s = 180.0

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
        if p.corner_pin_mm:
            yield from self._corner_pin(geometry)
        force = 0.0
        sweeps = self._sweep_positions(geometry)
        for number, along in enumerate(sweeps, start=1):
            self.feedback_message = f"sweeping the loop into the crease, {number}/{len(sweeps)}"
            force = max(force, (yield from self._sweep(geometry, along)))
            if number == 1 and p.reseat_pins:
                yield from self._reseat_pins(geometry, pin)
        yield from self._strokes(geometry)
        yield from self._lift(PRESS)
        if p.corner_sweep_mm:
            self.feedback_message = "laying the corner on its target"
            yield from self._corner_sweep(geometry)
        yield from self._let_go(geometry)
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
        travel = self.params.travel_speed_mm_s
        yield from self.move({t: h * [1, 1, 0] + up(high) for t, h in here.items()}, travel)
        yield from self.move({t: s * [1, 1, 0] + up(high) for t, s in spots.items()}, travel)
        yield from self.move(spots, self.params.speed_mm_s)
        for tip in spots:
            self.robot.set_impedance(tip, self._setpoint(force_n))
        yield from self.wait(0.3)

    def _setpoint(self, force_n: float) -> ImpedanceSetpoint:
        p = self.params
        return ImpedanceSetpoint(target_force_n=force_n, mass=p.mass_kg, damping=p.damping_ns_m,
                                 stiffness=p.stiffness_n_m)

    def _lift(self, *tips: str, release: bool = False) -> Iterator[None]:
        """The fingertips stop pressing and rise 40 mm together, in one move."""
        for tip in tips:
            self.robot.set_impedance(tip, None)
        here = {t: self.robot.fingertip_pose(t).position for t in tips}
        yield from self.move({t: h + up(0.04) for t, h in here.items()},
                             self.params.travel_speed_mm_s, settle_s=0.1)
        if release:
            for tip in tips:
                self.release(tip)

    def _pin_spots(self, geometry: FoldGeometry, pin: np.ndarray) -> dict[str, np.ndarray]:
        side = geometry.along * self.params.pin_spread_mm / 2000.0
        return {HOLD: pin + np.r_[side, 0.0002], SECOND_HOLD: pin + np.r_[-side, 0.0002]}

    def _pins_on_top(self, geometry: FoldGeometry, pin: np.ndarray) -> Iterator[None]:
        """Two fingers of the holding hand pin the layers from above (one point would let the
        flap turn about it)."""
        yield from self._press(self._pin_spots(geometry, pin), self.params.pin_force_n)

    def _reseat_pins(self, geometry: FoldGeometry, pin: np.ndarray) -> Iterator[None]:
        """Each pin in turn leaves the way a holder does and comes down on its spot again, the
        other one holding. Where the loop rises steeply by a pin as it comes down, the flap
        slides off the fingertip, which then presses the lower layer under the flap and pins
        nothing (seeds 2 and 3: the flap draped 13 mm up over g2, the corner free to flip
        over); once the first sweep has laid the loop low, the pin lands on the flap."""
        for tip, spot in sorted(self._pin_spots(geometry, pin).items(), reverse=True):
            yield from self.slide_out(geometry, [tip], self.params.holder_lift_mm / 1000.0)
            yield from self._press({tip: spot}, self.params.pin_force_n)

    def _corner_pin(self, geometry: FoldGeometry) -> Iterator[None]:
        """The third finger of the pinning hand comes down on the flap by its corner, the hand
        held still so the two pins stay. Free beyond the pins, the corner stands up once the
        nail leaves it, and a sweep pressing the loop by a pin flips it over the pins."""
        clear = self._on_fold(geometry, self.params.pin_mm + 30.0) + up(FOLD_HEIGHT_MAX_M)
        yield from self.move({PRESS: clear}, self.params.travel_speed_mm_s, settle_s=0.0)
        self.robot.hold_wrist(CORNER_HOLD, True)
        spot = self._on_fold(geometry, self.params.corner_pin_mm)
        yield from self._press({CORNER_HOLD: spot}, self.params.pin_force_n)
        self.robot.hold_wrist(CORNER_HOLD, False)

    def _corner_sweep(self, geometry: FoldGeometry) -> Iterator[None]:
        """The nail comes down on the flap 8 mm beyond the pins and slides out to
        ``corner_sweep_mm`` from `onto` under impedance. Where the flap beyond the pins has
        curled or turned up over them, this lays it back on the lower layer, its corner on
        the target (seed 2: C 19 mm up, 5.3 mm from A; after the sweep 1.4 mm up, 0.07 mm)."""
        p = self.params
        start = self._on_fold(geometry, p.pin_mm - 8.0)
        end = self._on_fold(geometry, p.corner_sweep_mm)
        here = self.robot.fingertip_pose(PRESS).position
        high = max(float(here[2]), geometry.table_z + FOLD_HEIGHT_MAX_M)
        yield from self.move({PRESS: here * [1, 1, 0] + up(high)}, p.travel_speed_mm_s,
                             settle_s=0.0)
        yield from self._slide(start, end, high, approach_m=0.005)

    def _slide(
        self, start: np.ndarray, end: np.ndarray, travel_z: float, approach_m: float
    ) -> Iterator[None]:
        """The nail goes over ``start`` at height ``travel_z``, comes down on it (slowly for
        the last ``approach_m``), slides to ``end`` under impedance and presses there."""
        p = self.params
        yield from self.move({PRESS: start * [1, 1, 0] + up(travel_z)}, p.travel_speed_mm_s,
                             settle_s=0.0)
        yield from self.move({PRESS: start + up(approach_m)}, p.travel_speed_mm_s, settle_s=0.0)
        yield from self.move({PRESS: start}, p.speed_mm_s, settle_s=0.0)
        self.robot.set_impedance(PRESS, self._setpoint(p.press_force_n))
        yield from self.wait(0.2)
        yield from self.move({PRESS: end}, p.speed_mm_s, settle_s=0.0)
        yield from self.wait(p.hold_at_nose_s)

    def _let_go(self, geometry: FoldGeometry) -> Iterator[None]:
        """The pins lift together, one move of their hand, while the nail still holds; then
        the nail. Lifted one at a time, those still down let the flap turn about them (seed 3
        with the corner pin: C rose 8.6 mm as g3 left, before g1 and g2 did). Each hand then
        leaves the sheet (:meth:`_clear_of_sheet`) so that nothing of it hides a marker from
        the final look: left over the crease's middle, the nail's finger reached across D's
        marker and the judge could not tell where A was (seed 1)."""
        pins = [HOLD, SECOND_HOLD] + ([CORNER_HOLD] if self.params.corner_pin_mm else [])
        self.feedback_message = "letting go: the pins lift"
        yield from self._lift(*pins)
        yield from self.wait(0.5)
        self.feedback_message = "letting go: the nail lifts"
        yield from self._lift(PRESS)
        self.feedback_message = "letting go: the hands leave the sheet"
        yield from self._clear_of_sheet(geometry, pins)
        yield from self._clear_of_sheet(geometry, [PRESS])
        for tip in [*pins, PRESS]:
            self.release(tip)

    def _clear_of_sheet(self, geometry: FoldGeometry, tips: list[str]) -> Iterator[None]:
        """Fingertips of one hand move together, 60 mm over the table, away from the sheet
        along the line from the first of them to its hand until they are 30 mm past the
        sheet's outline: the hand and the fingers then lie beyond the outline too."""
        here = {t: self.robot.fingertip_pose(t).position.copy() for t in tips}
        first = here[tips[0]]
        hand = self.robot.joint_positions(ARM_OF[tips[0]])
        direction = (hand - first)[:2]
        if np.linalg.norm(direction) < 1e-6:
            direction = -geometry.toward
        direction = direction / np.linalg.norm(direction)
        shift = geometry.leaving_distance(first, direction) + 0.03
        height = geometry.table_z + FOLD_HEIGHT_MAX_M
        goals = {t: np.r_[h[:2] + direction * shift, max(float(h[2]), height)]
                 for t, h in here.items()}
        rise = {t: np.r_[here[t][:2], goals[t][2]] for t in tips}
        yield from self.move(rise, self.params.travel_speed_mm_s, settle_s=0.0)
        yield from self.move(goals, self.params.travel_speed_mm_s, settle_s=0.1)

    def _pinch_leaves(self, geometry: FoldGeometry) -> Iterator[None]:
        self.robot.set_impedance(PINCH, None)
        self.robot.set_grip(PINCH, False)
        here = self.robot.fingertip_pose(PINCH).position.copy()
        yield from self.move({PINCH: here + up(0.01)}, 20.0, settle_s=0.0)
        away = np.r_[-geometry.toward * 0.03, 0.0]
        yield from self.move({PINCH: here + away + up(0.05)}, 40.0, settle_s=0.1)
        self.release(PINCH)

    def _sweep_positions(self, geometry: FoldGeometry) -> list[float]:
        """Where the sweeps cross the crease (m from its middle along it): evenly from end to
        end at most ``sweep_spacing_mm`` apart, the one nearest the middle first, then
        outward."""
        half = self._half_crease(geometry)
        count = int(np.ceil(2 * half / (self.params.sweep_spacing_mm / 1000.0))) + 1
        positions = np.linspace(-half, half, count).tolist()
        return sorted(positions, key=lambda a: (round(abs(a), 6), -a))

    def _sweep(self, geometry: FoldGeometry, along: float) -> Generator[None, None, float]:
        """Push the loop into the crease at ``along``: the nail comes down on the flap by the
        pins, slides across the fold under impedance to just inside its nose, presses there
        and lifts straight up. Pressed from above the loop only dents and stands up again;
        swept, its slack runs ahead of the nail into the nose, which bends sharp under it.
        Returns the force at the nose (0 where the camera sees no fold standing)."""
        found = self._inside_nose(geometry, along)
        if found is None:
            return 0.0
        end, travel = found
        flap_edge = -(geometry.reach_m - abs(along)) + 0.01
        start = geometry.point(max(flap_edge, self._beyond_pins(geometry)), along, CONTACT_HEIGHT_M)
        yield from self._slide(start, end, travel, approach_m=0.01)
        force = float(self.robot.fingertip_force(PRESS)[2])
        self.robot.set_impedance(PRESS, None)
        here = self.robot.fingertip_pose(PRESS).position
        yield from self.move({PRESS: here * [1, 1, 0] + up(travel)}, self.params.travel_speed_mm_s,
                             settle_s=0.0)
        return force

    def _strokes(self, geometry: FoldGeometry) -> Iterator[None]:
        """Stroke the fold under impedance from the crease's middle out to one end, then again
        from the middle out to the other (:meth:`_stroke`). The stroke pushes what slack the
        loop still has ahead of it; from the middle out, that leaves at the crease's ends.
        Stroked end to end, the return pass drove it into the other half, where it rose 40 mm
        in front of the nail and was shoved along with the whole sheet (seed 1: 50 mm across
        the table, the fold intact but A's last sighting 50 mm off)."""
        p = self.params
        half = self._half_crease(geometry)
        for number in range(1, p.strokes + 1):
            self.feedback_message = f"stroking the crease, {number}/{p.strokes}"
            for end in (half, -half):
                yield from self._stroke(geometry, end)

    def _stroke(self, geometry: FoldGeometry, end: float) -> Iterator[None]:
        """From the crease's middle out to ``end`` (m along it), the nail presses
        ``crease_inset_mm`` inside the sheet's outer edge, which the camera looks for
        ``track_ahead_mm`` ahead every ``track_step_mm``. Where the layers are not pressed
        yet, the fold's nose curves inward toward the crease's ends; a stroke along a straight
        line there leaves the paper and presses the table (measured on a folded 15 cm sheet:
        the nail on the table, no force on the paper, for the last third of each stroke)."""
        p = self.params
        inset = p.crease_inset_mm / 1000.0
        sign = 1.0 if end > 0 else -1.0
        edge = self._outer_edge(geometry, 0.0)
        across = (0.0 if edge is None else edge) - inset
        yield from self._press({PRESS: geometry.point(across, 0.0, CONTACT_HEIGHT_M)},
                               p.press_force_n, clearance_m=0.01, keep_height=False)
        step = p.track_step_mm / 1000.0
        stops = [*np.arange(step, abs(end), step), abs(end)]
        for along in (sign * a for a in stops):
            ahead = along + sign * p.track_ahead_mm / 1000.0
            edge = self._outer_edge(geometry, float(np.clip(ahead, -abs(end), abs(end))))
            if edge is not None:
                across = edge - inset
            yield from self.move({PRESS: geometry.point(across, along, CONTACT_HEIGHT_M)},
                                 p.speed_mm_s, settle_s=0.0)

    def _outer_edge(self, geometry: FoldGeometry, along: float) -> float | None:
        """Where the camera sees the folded sheet end across the fold at ``along`` (m from the
        crease toward the moving side, so negative where the fold lies inside its line)."""
        inside = -(geometry.reach_m - abs(along)) + 0.005  # on the fold, by the sheet's edge
        start = max(self._beyond_pins(geometry), inside)
        found = outer_edge(self.robot.camera_frame(CAMERA),
                           geometry.point(start, along, 0.0)[:2], geometry.toward,
                           length_m=0.02 - start, table_z=geometry.table_z)
        if found is None:
            return None
        edge = start + found
        self.context.signal("fold_edge_mm", edge * 1000)
        return edge

    def _half_crease(self, geometry: FoldGeometry) -> float:
        """How far sweeps and strokes reach from the crease's middle along it (m)."""
        return geometry.reach_m - self.params.end_margin_mm / 1000.0

    def _beyond_pins(self, geometry: FoldGeometry) -> float:
        """Across the fold (m from the crease), 10 mm past the pins toward it."""
        return -geometry.reach_m + (self.params.pin_mm + 10.0) / 1000.0

    def _inside_nose(
        self, geometry: FoldGeometry, along: float
    ) -> tuple[np.ndarray, float] | None:
        """Where a sweep at ``along`` ends: ``nose_inset_mm`` inside the outermost point the
        depth camera sees standing ``nose_height_mm`` above the table; and the height to travel
        at, clear of the loop. None where the camera sees no fold standing."""
        p = self.params
        across = np.linspace(self._beyond_pins(geometry), 0.02, 36)
        profile = np.array([geometry.point(t, along, 0.0)[:2] for t in across])
        heights = heights_above(self.robot.camera_frame(CAMERA), profile) - geometry.table_z
        paper = heights <= FOLD_HEIGHT_MAX_M  # higher up the camera sees the robot's own hand
        standing = np.flatnonzero(paper & (heights > p.nose_height_mm / 1000.0))
        if standing.size == 0:
            return None
        nose = float(across[standing[-1]])
        spot = geometry.point(nose - p.nose_inset_mm / 1000.0, along, CONTACT_HEIGHT_M)
        return spot, geometry.table_z + float(np.max(heights[paper])) + 0.02
