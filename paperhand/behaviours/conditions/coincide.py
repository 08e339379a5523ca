"""Two marked points of the sheet coincide, as the overhead camera measures them."""

from __future__ import annotations

import numpy as np
from pydantic import Field

from paperhand.behaviours.base import Condition
from paperhand.behaviours.origami_target import CannotTell, locate
from paperhand.behaviours.origami_vision import CAMERA, look, tracker
from paperhand.behaviours.registry import MarkedPoint, condition
from paperhand.params import Params
from paperhand.perception.corners import PARTIAL
from paperhand.perception.fold_model import OCCLUDER_M
from paperhand.perception.surface import heights_above
from paperhand.perception.uncovered import cover_offset
from paperhand.sheet import MARKER_SIDE_MM


class CoincideParams(Params):
    points: tuple[MarkedPoint, MarkedPoint] = Field(
        description="the moving point and the point it must lie on, e.g. [C, A]"
    )
    within_mm: float = Field(5.0, gt=0, description="largest accepted distance")
    in_plane: bool = Field(
        True, description="compare in the table plane, ignoring height (false: a corner "
        "standing up over the other one counts by its height too)"
    )
    camera: str = Field(CAMERA, description="the camera that measures the markers")


@condition(
    "coincide",
    CoincideParams,
    primary="points",
    robots=("dual-arm",),
    label=lambda p: f"{p.points[0]}={p.points[1]}",
)
class Coincide(Condition[CoincideParams]):
    """Two marked points of the sheet coincide, as the overhead camera measures them now.

    The first point moves (a fold brings it onto the second, the target); what cannot be seen
    is "cannot tell", a failure, never a pass (docs/origami.md, Vision).

    | what shows now                          | distance                                      |
    |-----------------------------------------|-----------------------------------------------|
    | both markers (≥ 60 % of each)           | between their centroids                       |
    | the moving marker, the target hidden,   | between the two where the fold that best      |
    | two or more of the target's fixed layer | explains the frame puts them; at least the    |
    |                                         | sliver bound (below)                          |
    | fewer than two of the fixed layer       | cannot tell: which of them show               |
    | less than 60 % of the moving marker     | cannot tell: whether the depth image shows    |
    |                                         | something standing over it (a finger?)        |
    | a frame no fold explains (> 2 px off)   | cannot tell: which marker                     |
    | a point never seen (whole)              | cannot tell                                   |

    Where part of the hidden target's marker shows beside the moving one, the sliver's width
    over √2 is a lower bound of their offset (:mod:`paperhand.perception.uncovered`), and the
    distance is never taken below it: a finger over the sliver lowers the bound, never raises
    the distance. With ``in_plane: false`` every row counts height too, from the current depth
    image: for a hidden target, how far the moving marker stands above the fixed layer's
    markers, below counting as much as above.
    """

    def evaluate(self) -> tuple[bool, str]:
        moving, target = self.params.points
        look(self.context, self.params.camera)
        corners = tracker(self.context)
        if moving not in corners.estimates:
            return False, f"cannot tell: never saw {moving}"
        lying = corners.estimates[moving]
        if lying.stale:
            shown = corners.shown.get(moving, 0.0)
            return False, (f"cannot tell: {moving}'s marker is covered ({shown:.0%} of it "
                           f"shows, {PARTIAL:.0%} needed; {self._cover(lying.position)})")
        where = locate(self.context, moving, target)
        if isinstance(where, CannotTell):
            return False, f"cannot tell: {where.reason}"
        if where.moving_shown < PARTIAL:
            return False, (f"cannot tell: {moving}'s marker is covered ({where.moving_shown:.0%} "
                           f"of it shows, {PARTIAL:.0%} needed; {self._cover(lying.position)})")
        delta = lying.position - where.position
        plane_m = float(np.linalg.norm(delta[:2]))
        height_m = 0.0 if self.params.in_plane else float(delta[2])
        note = ""
        if where.hidden and where.moving_xy is not None:
            plane_m = float(np.linalg.norm(where.moving_xy - where.position[:2]))
            height_m = 0.0 if self.params.in_plane else where.height_m
            note = f" ({target} hidden, placed by {', '.join(where.by)}"
            assert corners.frame is not None
            sliver = cover_offset(corners.frame, self.context.sheet.markers[target],
                                  where.position, MARKER_SIDE_MM / 1000.0)
            if sliver.lower_bound_m() > plane_m:
                note += (f"; what shows of {target}'s marker puts them at least "
                         f"{sliver.lower_bound_m() * 1000:.2f} mm apart")
                plane_m = sliver.lower_bound_m()
            note += ")"
        if not self.params.in_plane:
            note += f" ({height_m * 1000:+.1f} mm in height)"
        distance_mm = float(np.hypot(plane_m, height_m) * 1000.0)
        self.context.signal(f"distance_{moving}{target}_mm", distance_mm)
        message = f"{moving}–{target} {distance_mm:.2f} mm, limit {self.params.within_mm:g}{note}"
        return distance_mm <= self.params.within_mm, message

    def _cover(self, position: np.ndarray) -> str:
        """What the depth image shows over where a marker was last seen: something standing
        over it, or nothing higher than paper (the paper itself folded or curled over it)."""
        frame = tracker(self.context).frame
        assert frame is not None
        over = heights_above(frame, np.asarray(position, float)[None, :2])[0]
        if np.isfinite(over) and over > position[2] + OCCLUDER_M:
            return f"something stands {(over - position[2]) * 1000:.0f} mm over it, a finger?"
        return "nothing stands over it: the paper itself folded or curled over it?"
