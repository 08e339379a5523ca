"""Whether a marker the flap now mostly hides is still where it was last seen whole.

While a corner is held a few millimetres over its target, the flap hides most of the target's
marker and the layer under it may curl up into the unpressed loop, which no flat fold explains.
What the camera still sees of the target then answers the question directly: compared with the
marker's last whole sighting (same camera, same pose), every pixel the marker covered then
must now show its colour or be covered from above (by the flap, raised over it, by the moving
corner's marker, or by a finger), and its colour must show nowhere else around it. A marker
that slid shows its colour outside its old footprint, or bare paper inside it; a marker that
shows too little tells nothing, and the answer is "cannot tell".
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from paperhand.perception.colours import PALETTE
from paperhand.perception.corners import colour_mask
from paperhand.perception.surface import surface_heights
from paperhand.robots.interface import CameraIntrinsics, Frame

COVER_M = 0.0015
"""A pixel whose surface stands this much above the marker covers it (three depth-noise σ)."""
MIN_SHOWN = 0.1
"""At least this fraction of the old footprint must still show the marker's colour."""
MAX_BARE = 0.04
"""At most this fraction of the old footprint may show neither its colour nor a cover (mixed
pixels at the rim of what covers it)."""
MAX_STRAY_PX = 4
"""Pixels of its colour allowed outside the old footprint (grown by :data:`RIM_PX`)."""
RIM_PX = 2
NEAR_PX = 30
"""How far around the old footprint stray pixels of the colour are looked for."""


@dataclass(frozen=True)
class SightingCheck:
    """``shown``: the fraction of the old footprint that shows the colour now; ``under_corner``:
    the fraction the moving corner's marker covers; ``consistent``: nothing seen contradicts
    the marker being where it was; ``problem``: why it cannot be said to be there (None: it
    can)."""

    shown: float
    under_corner: float
    consistent: bool
    problem: str | None


def still_there(now: Frame, whole: Frame, colour: str, covers: set[str]) -> SightingCheck:
    """Compare ``now`` with the frame ``whole`` in which the marker of ``colour`` showed whole;
    ``covers`` are marker colours that can lie over it (the moving corner's)."""
    if not _same_view(whole.intrinsics, now.intrinsics):
        return SightingCheck(0.0, 0.0, False, "the camera moved since it was seen whole")
    if now.depth is None or whole.depth is None:
        return SightingCheck(0.0, 0.0, False, "no depth image")
    before = colour_mask(cv2.cvtColor(whole.rgb, cv2.COLOR_RGB2HSV), PALETTE[colour]) > 0
    if not before.any():
        return SightingCheck(0.0, 0.0, False, "its marker does not show in its last whole sighting")
    hsv = cv2.cvtColor(now.rgb, cv2.COLOR_RGB2HSV)
    shows = colour_mask(hsv, PALETTE[colour]) > 0
    kernel = np.ones((3, 3), np.uint8)
    inner = cv2.erode(before.astype(np.uint8), kernel) > 0
    if not inner.any():
        inner = before
    rim = cv2.dilate(before.astype(np.uint8), kernel, iterations=RIM_PX) > 0
    near = cv2.dilate(before.astype(np.uint8), kernel, iterations=NEAR_PX) > 0
    stray = int((shows & near & ~rim).sum())
    if stray > MAX_STRAY_PX:
        return SightingCheck(0.0, 0.0, False, f"{stray} px of its colour show beside where it was")
    height = surface_heights(whole)[inner]
    covered = surface_heights(now)[inner] > float(np.median(height)) + COVER_M
    by_corner = np.zeros_like(covered)
    for other in covers:
        by_corner |= (colour_mask(hsv, PALETTE[other]) > 0)[inner]
    covered |= by_corner
    showing = shows[inner]
    shown = float(showing.mean())
    under = float(by_corner.mean())
    bare = float((~showing & ~covered).mean())
    if bare > MAX_BARE:
        return SightingCheck(shown, under, False, f"{bare:.0%} of where it was shows bare paper")
    if shown < MIN_SHOWN:
        return SightingCheck(shown, under, True, f"only {shown:.0%} of it shows")
    return SightingCheck(shown, under, True, None)


def _same_view(a: CameraIntrinsics, b: CameraIntrinsics) -> bool:
    return ((a.width, a.height, a.fx, a.fy, a.cx, a.cy) == (b.width, b.height, b.fx, b.fy, b.cx, b.cy)
            and np.allclose(a.pose.position, b.pose.position, atol=1e-6)
            and np.allclose(a.pose.quaternion, b.pose.quaternion, atol=1e-6))

