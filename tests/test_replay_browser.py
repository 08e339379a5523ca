"""The replay page in headless Chromium: it loads without errors and its slider moves the view.

The page runs its own self-test when opened with ``#selftest``: it moves the slider to the
first and the last tick and writes the node statuses and frame it showed into the DOM, which
``chromium --dump-dom`` prints.
"""

from __future__ import annotations

import html
import json
import re
import shutil
import subprocess

import pytest
from _trace_double import ScriptedHand, run, sample_tree

from paperhand.trace.writer import TraceWriter
from paperhand.views.replay import write_report

CHROMIUM = next((shutil.which(name) for name in ("chromium", "chromium-browser")
                 if shutil.which(name)), None)


def _dump_dom(url: str, profile: str) -> str:
    command = [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
               "--disable-background-networking", "--disable-component-update", "--disable-sync",
               "--no-first-run", f"--user-data-dir={profile}", "--dump-dom", url]
    done = subprocess.run(command, capture_output=True, text=True, timeout=60, check=True)
    return done.stdout


@pytest.mark.skipif(CHROMIUM is None, reason="needs Chromium (Debian package 'chromium')")
def test_page_loads_without_errors_and_the_slider_changes_the_view(tmp_path):
    run(sample_tree(), ScriptedHand(), [TraceWriter(tmp_path / "run", frame_rate_hz=20)])
    page = write_report(tmp_path / "run")
    dom = _dump_dom(page.resolve().as_uri() + "#selftest", str(tmp_path / "profile"))
    errors = re.search(r'<pre id="page-errors">(.*?)</pre>', dom, re.S)
    assert errors is not None and errors.group(1) == "", errors and html.unescape(errors.group(1))
    result = re.search(r'<pre id="selftest-result">(.*?)</pre>', dom, re.S)
    assert result and result.group(1), "the page's self-test did not run"
    report = json.loads(html.unescape(result.group(1)))
    assert report["errors"] == []
    assert report["first"]["statuses"]["0.0"] == "s-RUNNING"
    assert report["last"]["statuses"]["0"] == "s-SUCCESS"
    assert report["changed_nodes"] >= 3 and report["forward_tick"] == 1
    assert report["cameras"] == 1 and report["changed_frames"] == 1
    assert report["last"]["clock"].startswith(f"tick {report['ticks'] - 1} ")
    assert report["event_rows"] >= 4 and report["plots"] >= 4


@pytest.mark.skipif(CHROMIUM is None, reason="needs Chromium (Debian package 'chromium')")
def test_a_script_error_in_the_page_is_caught(tmp_path):
    run(sample_tree(), ScriptedHand(), [TraceWriter(tmp_path / "run", frame_rate_hz=0)])
    page = write_report(tmp_path / "run")
    text = page.read_text()
    page.write_text(text.replace("buildTree(); buildFrames();", "noSuchFunction(); buildFrames();"))
    dom = _dump_dom(page.resolve().as_uri() + "#selftest", str(tmp_path / "profile"))
    errors = re.search(r'<pre id="page-errors">(.*?)</pre>', dom, re.S)
    assert errors is not None and "noSuchFunction" in errors.group(1)
    assert re.search(r'<pre id="selftest-result"></pre>', dom)
