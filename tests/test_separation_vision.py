"""Marker-area sheet counting on synthetic images (pure functions, no simulator)."""

import numpy as np
import pytest

from paperhand.perception.marker_count import (
    calibration_from_pinhole,
    sheets_past,
    strips_past,
)


def _image(strips_mm, direction=1, mm_per_px=0.25, width=400, height=20, noise=0.0, seed=0):
    """White card, black strips [x, x+1.5] mm; x = 0 at column 100 (or 300 when mirrored)."""
    rgb = np.full((height, width, 3), 235, np.uint8)
    ref = 100 if direction > 0 else 300
    for x in strips_mm:
        cols = [ref + direction * (x + k * mm_per_px) / mm_per_px for k in range(6)]
        for c in cols:
            if 0 <= round(c) < width:
                rgb[:, round(c)] = 10
    if noise:
        rng = np.random.default_rng(seed)
        rgb = np.clip(rgb + rng.normal(0, noise, rgb.shape), 0, 255).astype(np.uint8)
    fx = 80.0 / mm_per_px
    cx = ref + direction * 45.0 / mm_per_px
    calibration = calibration_from_pinhole(fx, cx, 80.0, 45.0, 1.5, direction)
    return rgb, calibration


@pytest.mark.parametrize("direction", [1, -1])
def test_counts_the_strips_past_the_threshold(direction):
    rgb, cal = _image([20.0, 18.5, 17.0, 3.0, 1.5, 0.0], direction)
    assert cal.column(0.0) == (100 if direction > 0 else 300)
    assert sheets_past(rgb, cal, 12.0) == 3
    assert sheets_past(rgb, cal, 19.9) == 1
    assert sheets_past(rgb, cal, 30.0) == 0
    assert strips_past(rgb, cal, 12.0) == pytest.approx(3.0, abs=0.2)


def test_noise_does_not_change_the_count():
    rgb, cal = _image([25.0, 23.5], noise=12.0)
    assert sheets_past(rgb, cal, 12.0) == 2


def _rendered(strips_mm, direction, mm_per_px=0.55, width=200, height=24):
    """As a renderer draws it: a column is black when its centre (c + 0.5 in image
    coordinates, pixel c spanning [c, c + 1)) lies on a strip [x, x + 1] mm."""
    fx, cx = 80.0 / mm_per_px, width / 2
    cal = calibration_from_pinhole(fx, cx, 80.0, 45.0, 1.0, direction)
    x = direction * (np.arange(width) + 0.5 - cal.reference_column) * mm_per_px
    rgb = np.full((height, width, 3), 244, np.uint8)
    for start in strips_mm:
        rgb[:, (x >= start) & (x <= start + 1.0)] = 5
    return rgb, cal


@pytest.mark.parametrize("direction", [1, -1])
def test_a_strip_short_of_the_threshold_is_not_past_it(direction):
    """A strip ending 0.1 mm short of x_thd has no pixel centre past it, in either image
    direction (seen: with the column at x_thd counted as past when the sheets move toward the
    image's left, a second card 1.3 mm short of x_thd read as 0.55 strips past it)."""
    short, _ = _rendered([13.9], direction)
    beyond, cal = _rendered([15.1], direction)
    assert strips_past(short, cal, 15.0) == 0.0
    assert sheets_past(beyond, cal, 15.0) == 1
    both, _ = _rendered([13.9, 30.0], direction)
    assert sheets_past(both, cal, 15.0) == 1
