"""A target mostly hidden under the held flap is where it was last seen whole only when what
still shows of its marker says so: synthetic frames of the 15 cm sheet, C held over A."""

import numpy as np
import pytest
from folded_frames import SHEET, FrameCamera, Placement, flat, folded, marker_rgb

from paperhand.behaviours.context import RunContext
from paperhand.behaviours.origami_target import CannotTell, Located, locate, steer_by
from paperhand.behaviours.origami_vision import look
from paperhand.perception.last_sighting import still_there

ORANGE, YELLOW = SHEET.markers["A"], SHEET.markers["C"]
LOOP_MM = 6.0
"""An unpressed loop this large leaves no flat fold explaining the frame; it lifts the flap
12 mm, so that the camera sees C's marker 2.5 mm farther out than it lies."""


def _held(off_mm=(6.0, 6.0), place=None, flap_up_mm=3.0, loop_mm=LOOP_MM):
    return folded(place or Placement(), off_mm=off_mm, flap_up_mm=flap_up_mm, loop_mm=loop_mm)


def test_what_shows_beside_the_held_corner_puts_the_target_where_it_was():
    check = still_there(_held().frame(1.0), flat().frame(0.0), ORANGE, {YELLOW})
    assert check.problem is None and check.shown >= 0.2, check


def test_a_target_that_slid_under_the_flap_is_not_where_it_was():
    slid = Placement(origin_mm=(-72.0, -75.0))
    check = still_there(_held(place=slid).frame(1.0), flat().frame(0.0), ORANGE, {YELLOW})
    assert check.problem is not None and not check.consistent, check


def test_a_scrap_of_its_colour_beside_it_is_a_contradiction():
    scene = _held()
    x, y = Placement().point_mm("A") / 1000.0
    scrap = np.array([[x + 0.012, y - 0.012], [x + 0.02, y - 0.012], [x + 0.02, y - 0.004],
                      [x + 0.012, y - 0.004]])
    scene.add(scrap, 0.0003, marker_rgb("A"))
    check = still_there(scene.frame(1.0), flat().frame(0.0), ORANGE, {YELLOW})
    assert "beside where it was" in (check.problem or ""), check


def test_a_target_the_corner_covers_shows_too_little_to_be_placed_but_is_under_it():
    scene = _held(off_mm=(0.0, 0.0), flap_up_mm=0.0)
    check = still_there(scene.frame(1.0), flat().frame(0.0), ORANGE, {YELLOW})
    assert check.problem is not None and check.problem.startswith("only"), check
    assert check.consistent and check.under_corner > 0.95


def _locate(scene):
    context = RunContext(robot=FrameCamera([flat().frame(0.0), scene.frame(1.0)]), sheet=SHEET)
    look(context)
    look(context)
    return context


def test_locate_falls_back_to_the_last_sighting_where_no_flat_fold_explains_the_loop():
    where = locate(_locate(_held()), "C", "A")
    assert isinstance(where, Located) and where.by == ("last sighting",), where
    assert np.allclose(where.position[:2] * 1000, Placement().point_mm("A"), atol=1.0)


@pytest.mark.parametrize("origin_mm", [(-72.0, -75.0), (-75.0, -72.0)])
def test_locate_cannot_tell_a_target_that_slid_under_an_unpressed_loop(origin_mm):
    where = locate(_locate(_held(place=Placement(origin_mm=origin_mm))), "C", "A")
    assert isinstance(where, CannotTell), where


def test_a_sliver_too_small_to_judge_by_is_enough_to_steer_by():
    scene = _held()
    x, y = Placement().point_mm("A")
    scene.finger((x - 6.0, y), (14.0, 30.0), 15.0)  # over most of what shows of A
    context = _locate(scene)
    assert isinstance(locate(context, "C", "A"), CannotTell)
    steer = steer_by(context, "C", "A")
    assert steer is not None
    assert np.allclose(steer[:2] * 1000, Placement().point_mm("A"), atol=1.0)


def test_nothing_to_steer_by_where_the_target_slid():
    context = _locate(_held(place=Placement(origin_mm=(-72.0, -75.0))))
    assert steer_by(context, "C", "A") is None


def test_the_corner_over_where_the_target_was_is_steered_by_but_judges_nothing():
    # 20 mm up on the loop, C's marker lying 4 mm short of A looks to lie right over it
    context = _locate(_held(off_mm=(4.0, 4.0), flap_up_mm=0.0, loop_mm=10.0))
    assert steer_by(context, "C", "A") is not None
    assert isinstance(locate(context, "C", "A"), CannotTell)
