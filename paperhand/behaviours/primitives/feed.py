"""``feed``: strokes of the feed finger that drag the top sheets forward by friction."""

from __future__ import annotations

import numpy as np
from py_trees.common import Status
from pydantic import Field

from paperhand.behaviours import finger_strokes
from paperhand.behaviours.base import Primitive
from paperhand.behaviours.registry import primitive
from paperhand.behaviours.stroke_params import FeedStroke, ReturnStroke

FEED = "feed_finger"
RETURN = "return_finger"


class FeedParams(FeedStroke):
    pinch: bool = Field(
        False,
        description="the return finger presses the protruding sheets from behind and strokes "
        "with the feed finger (its Table 1 path run backwards): a two-finger pinch-pull",
    )
    return_rest_rad: tuple[float, float] = Field(
        (-0.40, 1.40), description="(MP, IP) where the return finger waits, clear of the sheets"
    )


@primitive("feed", FeedParams, robots=("senoo-hand",), label=lambda p: f"{p.strokes}")
class Feed(Primitive[FeedParams]):
    """Feed-finger strokes (Table 1): the top sheets move by friction toward x_thd."""

    max_duration_s = 300.0

    def start(self) -> None:
        p, ctx = self.params, self.context
        self.counted = 0
        self.stroke = finger_strokes.start(
            ctx, FEED, p.sinusoid(), self.now, p.strokes, p.approach_s
        )
        if p.pinch:
            partner = ReturnStroke().sinusoid().reversed()
            finger_strokes.start(ctx, RETURN, partner, self.now, None, p.approach_s)
        else:
            finger_strokes.hold(ctx, RETURN, np.array(p.return_rest_rad), self.now, p.approach_s)

    def step(self) -> Status:
        self._count()
        if self.stroke.finished(self.now):
            if self.params.pinch:
                finger_strokes.stop(self.context, RETURN, self.now)
            return self.succeed(f"{self.params.strokes} stroke(s)")
        return Status.RUNNING

    def terminate(self, new_status: Status) -> None:
        if new_status == Status.INVALID and hasattr(self, "stroke"):
            finger_strokes.stop(self.context, FEED, self.now)
            if self.params.pinch:
                finger_strokes.stop(self.context, RETURN, self.now)
            self._count()

    def _count(self) -> None:
        done = self.stroke.strokes_done(self.now)
        if done > self.counted:
            finger_strokes.count(self.context, "feed_ops", done - self.counted)
            self.counted = done
