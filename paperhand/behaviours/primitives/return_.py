"""``return``: strokes of the return finger behind the protruding sheets, pushing all but the
top one back onto the stack while the feed finger rests pressing the top sheet."""

from __future__ import annotations

import numpy as np
from py_trees.common import Status
from pydantic import Field

from paperhand.behaviours import finger_strokes
from paperhand.behaviours.base import Primitive
from paperhand.behaviours.registry import primitive
from paperhand.behaviours.stroke_params import ReturnStroke

FEED = "feed_finger"
RETURN = "return_finger"


class ReturnParams(ReturnStroke):
    feed_lift_rad: float = Field(
        0.03,
        ge=0.0,
        le=0.3,
        description="the feed finger rests this much less flexed (IP) on the top sheet while "
        "returning: lighter than when feeding, so the return grip beats card-card friction",
    )


@primitive("return", ReturnParams, robots=("senoo-hand",), label=lambda p: f"{p.strokes}")
class Return(Primitive[ReturnParams]):
    """Return-finger strokes (Table 1) with the feed finger stopped on its boundary."""

    def start(self) -> None:
        p, ctx = self.params, self.context
        self.counted = 0
        feed_at_rest = finger_strokes.stop(ctx, FEED, self.now)
        pressing = ctx.memory.get(
            finger_strokes.FEED_PRESS_KEY, finger_strokes.rest_posture(ctx, FEED)
        )
        hold = pressing + np.array([0.0, p.feed_lift_rad])
        finger_strokes.hold(ctx, FEED, hold, self.now, p.approach_s)
        self.stroke = finger_strokes.start(
            ctx, RETURN, p.sinusoid(), self.now, p.strokes, p.approach_s, feed_at_rest, p.lead_in
        )

    def step(self) -> Status:
        self._count()
        if self.stroke.finished(self.now):
            return self.succeed(f"{self.params.strokes} stroke(s)")
        return Status.RUNNING

    def terminate(self, new_status: Status) -> None:
        if new_status == Status.INVALID and hasattr(self, "stroke"):
            finger_strokes.stop(self.context, RETURN, self.now)
            self._count()

    def _count(self) -> None:
        done = self.stroke.strokes_done(self.now)
        if done > self.counted:
            finger_strokes.count(self.context, "return_ops", done - self.counted)
            self.counted = done
