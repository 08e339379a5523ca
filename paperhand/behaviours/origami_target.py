"""Where a fold's target is now, seen or hidden under the flap: what ``coincide`` and
``adjust_corners`` measure the moving corner against.

Seen (its marker showing at least :data:`~paperhand.perception.corners.PARTIAL` of its area),
the target is where its marker's centroid is. Hidden, it is where the fold that best explains
the current frame puts it (:mod:`paperhand.perception.fold_model`), and that needs two markers
of the target's fixed layer to show and the fold to explain what shows. Where no flat fold
explains the frame (the layers still curl up in the unpressed loop while the corner is held
over its target), it is where it was last seen whole if what still shows of its marker says
so (:mod:`paperhand.perception.last_sighting`); otherwise it cannot be told. Each fit starts
from the last one of the same fold, kept in ``memory["fold_fit"]`` (``(moving, target)`` ->
:class:`~paperhand.perception.fold_model.Fold`), the first from the markers' last whole
sightings; where neither explains the frame, a fit from where the fixed layer's markers show
now (a sheet that slid farther than a fit reaches from where it was).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from paperhand.behaviours.context import RunContext
from paperhand.behaviours.origami_vision import tracker
from paperhand.perception.corners import MIN_PIXELS, PARTIAL, find_markers
from paperhand.perception.fold_model import (
    LAYER_M,
    Evidence,
    Fold,
    crease_of,
    fit_fold,
    fixed_layer,
    marker_square,
    pose_from,
    problem,
)
from paperhand.perception.last_sighting import SightingCheck, still_there

FIT_PX = 2.0
"""The fold must explain every marker colour to within this many pixels (count over a side,
centroid shift): more, and something the model does not know is in the picture. Mixed pixels
at marker edges leave about one."""


@dataclass(frozen=True)
class Located:
    """The target now (3D, base frame). Hidden, with the fixed-layer markers that placed it
    (``by``), the moving point where the same fold puts it, how much of the moving marker no
    finger hides, and how far it stands above the fixed layer now (m)."""

    position: np.ndarray
    hidden: bool
    by: tuple[str, ...] = ()
    moving_xy: np.ndarray | None = None
    moving_shown: float = 1.0
    height_m: float = 0.0


@dataclass(frozen=True)
class CannotTell:
    reason: str


def locate(context: RunContext, moving: str, target: str) -> Located | CannotTell:
    """Where ``target`` is in the last frame of the run's tracker, for the valley fold that
    brings ``moving`` onto it."""
    by_fold = _by_fold(context, moving, target)
    if isinstance(by_fold, Located) or target not in tracker(context).whole:
        return by_fold
    kept = _by_last_sighting(context, moving, target)
    if isinstance(kept, Located):
        return kept
    return CannotTell(f"{by_fold.reason}; nor is it where it was last seen whole: {kept.reason}")


def _by_last_sighting(context: RunContext, moving: str, target: str) -> Located | CannotTell:
    check = _last_sighting_check(context, moving, target)
    if check.problem is not None:
        return CannotTell(check.problem)
    corners = tracker(context)
    return Located(corners.whole[target].estimate.position, hidden=True, by=("last sighting",),
                   moving_shown=corners.shown.get(moving, 0.0))


def steer_by(context: RunContext, moving: str, target: str) -> np.ndarray | None:
    """For control, not for a verdict: where the target was last seen whole, when nothing the
    camera sees contradicts it being there (what shows of its old footprint shows its colour,
    the rest is covered by the flap, a finger or the corner's marker). Too little of it may
    show to judge by, since it may have moved where nothing shows; the task's check judges
    afterwards."""
    corners = tracker(context)
    if corners.frame is None or target not in corners.whole or moving not in context.sheet.markers:
        return None
    if not _last_sighting_check(context, moving, target).consistent:
        return None
    return corners.whole[target].estimate.position


def _last_sighting_check(context: RunContext, moving: str, target: str) -> SightingCheck:
    """The last frame against the target's last whole sighting (both must exist)."""
    corners = tracker(context)
    assert corners.frame is not None
    markers = context.sheet.markers
    return still_there(corners.frame, corners.whole[target].frame, markers[target],
                       {markers[moving]} if moving in markers else set())


def _by_fold(context: RunContext, moving: str, target: str) -> Located | CannotTell:
    corners = tracker(context)
    last = corners.estimates.get(target)
    frame = corners.frame
    if last is None or frame is None:
        return CannotTell(f"never saw {target}")
    if not last.stale:
        return Located(last.position, hidden=False)
    sheet, markers = context.sheet, corners.markers
    if target not in corners.whole:
        return CannotTell(f"{target} hidden and never seen whole")
    fixed = [p for p in fixed_layer(sheet, moving, target) if p in markers]
    known = {p: corners.whole[p].estimate.position for p in [target, *fixed] if p in corners.whole}
    table_z = float(np.median([position[2] for position in known.values()]))
    lying = corners.estimates.get(moving)
    flap_z = table_z + LAYER_M if lying is None or lying.stale else float(lying.position[2])
    fits = context.memory.setdefault("fold_fit", {})
    first = Fold(pose_from(sheet, known), np.zeros(2))
    starts = [fits[(moving, target)], first] if (moving, target) in fits else [first]
    sightings = find_markers(frame, {markers[p] for p in fixed})
    now = {p: sightings[markers[p]].position for p in fixed
           if markers[p] in sightings and sightings[markers[p]].position is not None}
    if len(now) >= 2:  # where the fixed layer's markers show now: a sheet that slid far
        starts.append(Fold(pose_from(sheet, now), np.zeros(2)))
    task = problem(sheet, moving, target, frame, table_z, flap_z)
    fold, seen = fit_fold(task, starts[0])
    for start in starts[1:]:
        if seen.worst()[1] <= FIT_PX:
            break
        retry, again = fit_fold(task, start)
        if again.worst()[1] < seen.worst()[1]:
            fold, seen = retry, again
    colour = markers[moving]
    showing = [p for p in fixed if seen.predicted[markers[p]] >= MIN_PIXELS
               and seen.unhidden[markers[p]] >= PARTIAL]
    if len(showing) < 2:
        shown = f"only {', '.join(showing)}" if showing else "none"
        return CannotTell(f"{target} hidden and {shown} of its fixed layer ({', '.join(fixed)}) "
                          "visible")
    fits[(moving, target)] = fold
    worst, mismatch = seen.worst()
    if mismatch > FIT_PX:
        name = next((f"{p}'s marker" for p, c in markers.items() if c == worst),
                    "the sheet's outline")
        return CannotTell(f"{target} hidden and no fold explains what shows of {name} "
                          f"({mismatch:.1f} px off)")
    centre = {p: marker_square(sheet, p).mean(axis=0) for p in (moving, target)}
    crease = crease_of(sheet, moving, target, fold)
    layer_z = _median_z(task.seen, [markers[p] for p in showing])
    moving_z = _median_z(task.seen, [colour])
    shown = seen.unhidden[colour] if seen.predicted[colour] >= MIN_PIXELS else 0.0
    return Located(np.r_[fold.to_table(centre[target]), layer_z], True, tuple(showing),
                   fold.to_table(crease.reflect(centre[moving])), shown, moving_z - layer_z)


def _median_z(seen: Evidence, colours: list[str]) -> float:
    """The median height of the unhidden pixels of these colours; NaN where none show."""
    mask = np.zeros_like(seen.hidden)
    for colour in colours:
        mask |= seen.masks[colour]
    heights = seen.z[mask & ~seen.hidden]
    return float(np.median(heights)) if heights.size else float("nan")
