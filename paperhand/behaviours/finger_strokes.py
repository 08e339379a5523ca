"""Hand-over of a finger between stroke primitives, on stroke boundaries.

``context.memory["strokes"]`` maps a joint group to the :class:`PeriodicStroke` last handed to
the robot for it. A primitive that takes a finger asks the running stroke to stop at its next
boundary and starts its own stroke there, so a finger never jumps mid-stroke. Counts of
strokes sent go to ``context.signals`` as ``<counter>`` (e.g. ``feed_ops``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from paperhand.behaviours.context import RunContext
from paperhand.robots.interface import JointReference
from paperhand.robots.periodic import PeriodicStroke, Sinusoid

MEMORY_KEY = "strokes"
REFERENCE_KEY = "stroke_references"
"""What each group's controller follows: the last stroke, or a hand-over to it."""
FEED_PRESS_KEY = "feed_press_posture"
"""The boundary posture of the last feed stroke: where the feed finger presses the top sheet
(returns hold it there, a little lighter, however many follow one another)."""
SETTLED_RAD = 0.05
"""A finger this close (every joint) to a stroke's boundary starts it with a short settle
instead of an approach and lead-in: it is already on its path."""
SETTLE_S = 0.02


@dataclass(frozen=True)
class Handover:
    """The finger follows ``previous`` until ``at_s`` (where it reaches its boundary), then
    ``following``: a stroke queued behind one still under way never cuts its approach."""

    previous: JointReference
    following: JointReference
    at_s: float

    def __call__(self, t: float) -> np.ndarray:
        return self.previous(t) if t < self.at_s else self.following(t)


def _send(
    context: RunContext, group: str, stroke: PeriodicStroke, now: float, begin_s: float
) -> None:
    """Hand ``stroke`` (beginning at ``begin_s``) to the robot; what the finger follows now
    keeps it until then."""
    sent = context.memory.setdefault(REFERENCE_KEY, {})
    previous = sent.get(group)
    while isinstance(previous, Handover) and now >= previous.at_s:
        previous = previous.following  # a hand-over already made
    reference: JointReference = stroke
    if previous is not None and begin_s > now:
        reference = Handover(previous, stroke, begin_s)
    context.memory[MEMORY_KEY][group] = stroke
    sent[group] = reference
    context.robot.set_joint_reference(group, reference)


def running(context: RunContext, group: str) -> PeriodicStroke | None:
    return context.memory.setdefault(MEMORY_KEY, {}).get(group)


def stop(context: RunContext, group: str, now: float) -> float:
    """Stop ``group``'s stroke at its next boundary; returns when the finger is at rest there."""
    stroke = running(context, group)
    if stroke is None:
        return now
    return max(now, stroke.stop_at_next_boundary(now))


def rest_posture(context: RunContext, group: str) -> np.ndarray:
    """Where ``group`` rests: the boundary of its last stroke, or where it is now."""
    stroke = running(context, group)
    if stroke is None:
        return context.robot.joint_positions(group)
    return stroke.sinusoid.boundary_posture


def start(
    context: RunContext,
    group: str,
    sinusoid: Sinusoid,
    now: float,
    strokes: int | None,
    approach_s: float,
    not_before_s: float = 0.0,
    lead_in: bool = True,
) -> PeriodicStroke:
    """Start ``strokes`` periods on ``group`` at its next boundary (after an approach, entered
    from the far side of the path with ``lead_in``)."""
    begin = max(stop(context, group, now), not_before_s)
    origin = rest_posture(context, group)
    off = float(np.max(np.abs(origin - sinusoid.boundary_posture)))
    if running(context, group) is None:
        approach = approach_s
    elif off < 1e-9:
        approach = 0.0
    elif off < SETTLED_RAD:
        approach, lead_in = min(approach_s, SETTLE_S), False
    else:
        approach = approach_s
    lead_in = lead_in and strokes != 0
    stroke = PeriodicStroke(sinusoid, begin, origin, strokes, approach, lead_in=lead_in)
    _send(context, group, stroke, now, begin)
    return stroke


def hold(
    context: RunContext, group: str, posture: np.ndarray, now: float, approach_s: float
) -> PeriodicStroke:
    """Bring ``group`` to ``posture`` after its current stroke's boundary and keep it there."""
    zeros = np.zeros_like(posture, dtype=float)
    still = Sinusoid(zeros, np.asarray(posture, dtype=float), zeros, 1.0)
    return start(context, group, still, now, 0, approach_s)


def cut_short(context: RunContext, group: str, now: float, approach_s: float) -> PeriodicStroke:
    """Leave ``group``'s stroke now and go straight back to its boundary posture."""
    stroke = running(context, group)
    if stroke is None:
        return hold(context, group, context.robot.joint_positions(group), now, approach_s)
    posture = stroke.sinusoid.boundary_posture
    zeros = np.zeros_like(posture)
    back = PeriodicStroke(Sinusoid(zeros, posture, zeros, 1.0), now, stroke(now), 0, approach_s)
    _send(context, group, back, now, now)
    return back


def count(context: RunContext, counter: str, strokes: int) -> None:
    context.signal(counter, context.signals.get(counter, 0.0) + strokes)
