"""``top_sheet_separated`` on scripted marker areas (camera) and range readings (laser), no
simulator."""

import types

import py_trees

from paperhand.behaviours.conditions import top_sheet_separated as module
from paperhand.behaviours.context import RunContext


def _events(monkeypatch, areas):
    """Tick the condition once per area (the marker area past x_sep and x_sep − margin)."""
    robot = types.SimpleNamespace(time_s=0.0)
    monkeypatch.setattr(module.stack_vision, "strips_past", lambda ctx, p, x: areas[k])
    context = RunContext(robot=robot, sheet=None)
    condition = module.TopSheetSeparated("left", module.TopSheetSeparatedParams())
    condition.setup(context=context)
    events = []
    for k in range(len(areas)):
        robot.time_s = 0.005 * k
        condition.tick_once()
        events.append(condition.status == py_trees.common.Status.SUCCESS)
    return events, context.memory.get(module.SEPARATED_KEY, 0)


def test_a_tumbling_marker_is_one_separation(monkeypatch):
    """A card tipping over the floor's end: its marker past x_sep, then a slanted part of it
    that shrinks and grows as it tumbles through the view (as measured on seed 9 of
    sheet-separation-fast), then nothing. One separation, once the view is clear."""
    events, count = _events(monkeypatch, [1.1, 1.2, 0.46, 0.32, 0.27, 0.82, 0.39, 0.05, 0.0])
    assert events == [False] * 7 + [True, False]
    assert count == 1


def test_no_separation_before_a_marker_was_seen_past_x_sep(monkeypatch):
    events, count = _events(monkeypatch, [0.0, 0.3, 0.0])
    assert not any(events) and count == 0


def _laser_events(readings):
    """Tick the laser condition once per (x_sep reading, reading beside it nearer the stack),
    in mm (−1000: the ray hits nothing), 5 ms apart."""
    frame: dict[str, float] = {}
    robot = types.SimpleNamespace(time_s=0.0, range_m=lambda name: frame[name] / 1000.0)
    context = RunContext(robot=robot, sheet=None)
    params = module.TopSheetSeparatedParams(sensor="laser")
    condition = module.TopSheetSeparated("left", params)
    condition.setup(context=context)
    events = []
    for k, (sep, near) in enumerate(readings):
        robot.time_s = 0.005 * k
        frame.update(laser_sep=sep, laser_sep_near=near)
        condition.tick_once()
        events.append(condition.status == py_trees.common.Status.SUCCESS)
    return events, context.memory.get(module.SEPARATED_KEY, 0)


NONE = -1000.0


def test_a_sheet_slipping_back_from_the_x_sep_laser_is_not_gone():
    """A sheet whose edge stopped at the x_sep beam slips out of it for 0.37 s while the
    fingers press and return (seed 6 of sheet-separation-fast with the laser), then is fed
    on and drops: one separation, once neither beam sees it."""
    readings = (
        [(35.5, 35.0)] * 5 + [(NONE, 36.0)] * 74 + [(34.8, 34.5)] * 20 + [(NONE, NONE)] * 20
    )
    events, count = _laser_events(readings)
    last_seen = 5 + 74 + 20 - 1
    assert count == 1 and events.index(True) == last_seen + 10  # sep_gone_s: 0.05 s later


def test_a_finger_at_the_laser_beside_x_sep_is_not_a_sheet():
    """The return finger at rest crosses the beam beside x_sep 47.6 mm away, beyond
    ``sep_range_mm``: it does not hold a dropped sheet's separation back."""
    events, count = _laser_events([(35.5, 35.0)] * 5 + [(NONE, 47.6)] * 20)
    assert count == 1 and events.index(True) == 4 + 10
