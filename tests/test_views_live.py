"""The live terminal view redraws the tree, throttled, and ends with the result."""

from __future__ import annotations

import io
import re

from _trace_double import ScriptedHand, run, sample_tree
from rich.console import Console

from paperhand.views.live import LiveView


def test_live_view_shows_statuses_time_and_the_running_primitive():
    out = io.StringIO()
    view = LiveView(Console(file=out, force_terminal=True, width=100), redraw_hz=1e6)
    run(sample_tree(), ScriptedHand(), [view])
    text = re.sub(r"\x1b\[[0-9;?]*[a-zA-Z]", "", out.getvalue())
    assert "running: stroke" in text and "real-time factor" in text
    assert "✘ blocked" in text and "stroke blocked by the case" in text
    assert "sample: SUCCESS" in text
    final = text[text.rfind("sample   t ="):]
    assert "✔ task" in final and "running: -" in final
    assert view.redraws > 10


def test_live_view_redraws_at_most_at_its_rate():
    view = LiveView(Console(file=io.StringIO(), force_terminal=True), redraw_hz=0.001)
    run(sample_tree(), ScriptedHand(), [view])
    assert view.redraws == 2  # the first tick's view and the final one
