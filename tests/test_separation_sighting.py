"""``top_sheet_separated`` with the camera, on scripted marker areas (no simulator)."""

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
