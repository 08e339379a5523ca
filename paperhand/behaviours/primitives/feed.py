"""``feed``: strokes of the feed finger that drag the top sheets forward by friction."""

from __future__ import annotations

import numpy as np
from py_trees.common import Status
from pydantic import Field, model_validator

from paperhand.behaviours import finger_strokes
from paperhand.behaviours.base import Primitive
from paperhand.behaviours.registry import primitive
from paperhand.behaviours.stroke_params import FeedStroke
from paperhand.robots.senoo_hand import stroke_within_limits

FEED = "feed_finger"
RETURN = "return_finger"


class FeedParams(FeedStroke):
    finish_stroke: bool = Field(
        True,
        description="when interrupted, finish the stroke to its boundary (Table 1 routine) "
        "or go straight back to the boundary posture (§6.2: return earlier on overlap)",
    )
    return_rest_rad: tuple[float, float] = Field(
        (-0.2174, 1.4451),
        description="(MP, IP) where the return finger waits, clear of the sheets: the boundary "
        "of its Table 1 stroke",
    )

    @model_validator(mode="after")
    def _rest_within_limits(self) -> FeedParams:
        for joint, angle in zip(("return_mp", "return_ip"), self.return_rest_rad, strict=True):
            ok, message = stroke_within_limits(joint, angle, 0.0)
            if not ok:
                raise ValueError(message.replace("would sweep", "would rest at"))
        return self


@primitive("feed", FeedParams, robots=("senoo-hand",), label=lambda p: f"{p.strokes}")
class Feed(Primitive[FeedParams]):
    """Feed-finger strokes (Table 1): the top sheets move by friction toward x_thd."""

    max_duration_s = 300.0

    def start(self) -> None:
        p, ctx = self.params, self.context
        self.counted = 0
        ctx.memory[finger_strokes.FEED_PRESS_KEY] = p.sinusoid().boundary_posture
        self.stroke = finger_strokes.start(
            ctx, FEED, p.sinusoid(), self.now, p.strokes, p.approach_s, lead_in=p.lead_in
        )
        finger_strokes.hold(ctx, RETURN, np.array(p.return_rest_rad), self.now, p.approach_s)

    def step(self) -> Status:
        self._count()
        if self.stroke.finished(self.now):
            return self.succeed(f"{self.params.strokes} stroke(s)")
        return Status.RUNNING

    def terminate(self, new_status: Status) -> None:
        if new_status == Status.INVALID and hasattr(self, "stroke"):
            if self.params.finish_stroke:
                finger_strokes.stop(self.context, FEED, self.now)
            else:
                finger_strokes.cut_short(self.context, FEED, self.now, self.params.approach_s)
            self._count()

    def _count(self) -> None:
        done = self.stroke.strokes_done(self.now)
        if done > self.counted:
            finger_strokes.count(self.context, "feed_ops", done - self.counted)
            self.counted = done
