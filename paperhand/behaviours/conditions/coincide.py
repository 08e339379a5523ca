"""Two marked points of the sheet coincide, as the overhead camera measures them."""

from __future__ import annotations

import numpy as np
from pydantic import Field

from paperhand.behaviours.base import Condition
from paperhand.behaviours.origami_vision import CAMERA, look, tracker
from paperhand.behaviours.registry import MarkedPoint, condition
from paperhand.params import Params
from paperhand.perception.corners import CornerEstimate, CornerTracker
from paperhand.perception.uncovered import footprint_excess
from paperhand.sheet import MARKER_SIDE_MM


class CoincideParams(Params):
    points: tuple[MarkedPoint, MarkedPoint] = Field(description="the two points, e.g. [C, A]")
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
    """Two marked points of the sheet coincide, as the overhead camera measures them.

    | markers seen                         | distance                                     |
    |--------------------------------------|----------------------------------------------|
    | both                                 | between their centroids                      |
    | one hidden, last seen within a side  | how far the two markers' joint footprint     |
    | of the other (which may show only in | reaches beyond one marker's square (the      |
    | part, under a finger)                | uncovered part of the hidden one)            |
    | one hidden farther away, or neither  | between the centroids, last sightings kept   |
    | shows at all                         |                                              |

    A marker lying on the one it should cover hides it: comparing its centroid with the hidden
    one's last sighting would trust a stale position and a centroid that any finger over the
    lying marker shifts.

    With ``in_plane: false`` every row counts height too; for a lying marker, how far it
    stands above the hidden one's last sighting. A fold whose corner springs up off its
    target is then not done, however well the two line up seen from above. A lying marker
    below that sighting counts no height: the hidden one was last seen coming down onto it
    (where the layers press into each other, the renderer may show the lower marker over
    the upper one; seed 7 read 6.3 mm "below" for a fold 0.18 mm off).
    """

    def evaluate(self) -> tuple[bool, str]:
        first, second = self.params.points
        seen = look(self.context, self.params.camera)
        if first not in seen or second not in seen:
            missing = [p for p in (first, second) if p not in seen]
            return False, f"never saw {', '.join(missing)}"
        delta = seen[first].position - seen[second].position
        if self.params.in_plane:
            delta = delta[:2]
        distance_mm = float(np.linalg.norm(delta) * 1000.0)
        stale = [p for p in (first, second) if seen[p].stale]
        note = f" ({', '.join(stale)} hidden, last seen)" if stale else ""
        corners = tracker(self.context)
        lying = self._lying_on_hidden(seen, corners)
        if lying is not None and corners.frame is not None:
            hidden, on_top, where = lying
            markers = self.context.sheet.markers
            off_m = footprint_excess(corners.frame, markers[hidden], markers[on_top], where[:2],
                                     MARKER_SIDE_MM / 1000.0)
            height_m = 0.0 if self.params.in_plane else float(where[2] - seen[hidden].position[2])
            distance_mm = float(np.hypot(off_m, max(height_m, 0.0)) * 1000.0)
            note = f" (uncovered part of {hidden}'s marker under {on_top}'s"
            if not self.params.in_plane:
                note += f", {height_m * 1000:+.1f} mm in height"
                if height_m < 0:
                    note += f", not counted: {hidden} was last seen above, on its way down"
            note += ")"
        self.context.signal(f"distance_{first}{second}_mm", distance_mm)
        message = f"{first}–{second} {distance_mm:.2f} mm, limit {self.params.within_mm:g}{note}"
        return distance_mm <= self.params.within_mm, message

    def _lying_on_hidden(
        self, seen: dict[str, CornerEstimate], corners: CornerTracker
    ) -> tuple[str, str, np.ndarray] | None:
        """The hidden point, the point whose marker lies on it (the one showing more of its
        marker) and where that marker shows now (3D), when the hidden one was last seen within a
        marker side of it. Partly covered by a finger, the lying marker still says where to
        look beside it."""
        hidden, lying = sorted(self.params.points, key=corners.shown_fraction)
        if not seen[hidden].stale:
            return None
        glimpse = corners.showing.get(lying)
        if not seen[lying].stale:
            where = seen[lying].position
        elif glimpse is not None and glimpse.position is not None:
            where = glimpse.position
        else:
            return None
        if np.linalg.norm(seen[hidden].position[:2] - where[:2]) * 1000.0 > MARKER_SIDE_MM:
            return None
        return hidden, lying, where
