"""Plots of a traced run: the seeds' figures, drawn from whatever the trace holds."""

from __future__ import annotations

import re
from pathlib import Path

import matplotlib.image
from _trace_double import ScriptedHand, run, sample_tree

from paperhand.session import run as run_task
from paperhand.trace.reader import read_trace
from paperhand.trace.writer import TraceWriter
from paperhand.views.plots import FIGURES, _stack_frame, plot_run


def test_plot_run_draws_the_figures_the_trace_has_data_for(tmp_path):
    run(sample_tree(), ScriptedHand(), [TraceWriter(tmp_path, frame_rate_hz=0)])
    paths = plot_run(tmp_path)
    names = sorted(path.name for path in paths)
    assert names == ["corner_distance.png", "fingertip_force_z.png", "fingertip_xy.png",
                     "fingertip_y.png", "signals.png"]
    for path in paths:
        image = matplotlib.image.imread(path)
        assert image.shape[0] > 200 and image.std() > 0.05


def test_a_truncated_run_still_plots(tmp_path):
    run(sample_tree(), ScriptedHand(), [TraceWriter(tmp_path, frame_rate_hz=0)], stop_after=5)
    assert len(plot_run(tmp_path, tmp_path / "figs")) >= 3


def test_plots_of_a_time_window(tmp_path):
    run(sample_tree(), ScriptedHand(), [TraceWriter(tmp_path, frame_rate_hz=0)])
    paths = plot_run(tmp_path, tmp_path / "window", window_s=(0.0, 0.2))
    assert "corner_distance.png" not in {path.name for path in paths}
    assert len(paths) == 4


def test_titles_cite_a_paper_only_for_a_run_of_the_robot_it_used(tmp_path):
    run(sample_tree(), ScriptedHand(), [TraceWriter(tmp_path, frame_rate_hz=0)])
    trace = read_trace(tmp_path)
    for robot, cited, other in (("senoo-hand", "Senoo", "Namiki"), ("dual-arm", "Namiki", "Senoo"),
                                ("scripted-hand", None, None)):
        trace.header["robot"] = robot
        titles = " ".join(axis.get_title() for draw in FIGURES.values()
                          if (figure := draw(trace)) is not None for axis in figure.axes)
        assert other is None or other not in titles
        assert (cited in titles) if cited else ("Senoo" not in titles and "Namiki" not in titles)


def test_every_signal_the_trace_format_lists_as_published_is_published():
    root = Path(__file__).parents[1]
    table = (root / "docs" / "trace-format.md").read_text().split("## Signals in a trace")[1]
    rows = [line for line in table.split("\n\n", 2)[1].splitlines() if line.startswith("| `")]
    source = "\n".join(p.read_text() for p in (root / "paperhand" / "behaviours").rglob("*.py"))
    for row in rows:
        for name in re.findall(r"`([a-z_]+(?:XY)?[a-z_]*)`", row.split("|")[1]):
            pattern = re.escape(name).replace("XY", r"\{[^}]+\}\{[^}]+\}")
            assert re.search(rf"[\"'f]+{pattern}[\"']", source), name


def test_a_separation_run_draws_senoo_figures_in_the_stack_frame(tmp_path):
    run_task(
        "sheet-separation",
        seed=1,
        out_dir=tmp_path,
        overrides={"timeout_s": "0.6"},
        observers=lambda folder: [TraceWriter(folder, frame_rate_hz=0)],
    )
    names = {path.name for path in plot_run(tmp_path)}
    assert {"senoo_fig10_11.png", "senoo_fig12.png"} <= names
    feed = _stack_frame(read_trace(tmp_path), "feed")
    pressing = feed[:, 1].min()
    assert 0.0 < pressing < 6.0, pressing  # the tip centre a radius or less off the face
    assert feed[:, 0].max() - feed[:, 0].min() > 20.0  # it strokes along the cards
