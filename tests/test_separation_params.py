"""Parameter models of the sheet-separation primitives, conditions and world."""

import math

import pytest
from pydantic import ValidationError

from paperhand.behaviours.conditions.sheets_past import SheetsPastParams
from paperhand.behaviours.primitives.feed import FeedParams
from paperhand.behaviours.primitives.return_ import ReturnParams
from paperhand.behaviours.registry import specs
from paperhand.world.card_stack import CardStackParams


def test_defaults_are_table_1():
    feed, back = FeedParams(), ReturnParams()
    assert (feed.mp_offset_rad, feed.ip_offset_rad) == (0.20, 1.20)
    assert (feed.mp_amplitude_rad, feed.ip_amplitude_rad) == (0.10, 0.30)
    assert (back.mp_offset_rad, back.ip_offset_rad) == (-0.30, 1.30)
    assert (back.mp_amplitude_rad, back.ip_amplitude_rad) == (0.12, 0.20)
    for p in (feed, back):
        assert p.omega_rad_s == pytest.approx(8 * math.pi)
        assert (p.mp_phase_rad, p.ip_phase_rad) == pytest.approx((math.pi, math.pi / 2))


@pytest.mark.parametrize(
    "bad",
    [
        {"ip_offset_rad": 1.7, "ip_amplitude_rad": 0.3},
        {"mp_offset_rad": -1.1, "mp_amplitude_rad": 0.2},
        {"omega_rad_s": 0.0},
        {"omega_rad_s": -3.0},
        {"strokes": 0},
        {"ip_amplitude_rad": -0.1},
        {"return_rest_rad": (-0.4, 2.5)},
    ],
)
def test_meaningless_strokes_are_refused(bad):
    with pytest.raises(ValidationError):
        FeedParams(**bad)


def test_registered_for_the_senoo_hand_only():
    registry = specs()
    for name in ("feed", "return", "sheets_past", "top_sheet_separated", "sheets_separated"):
        assert registry[name].robots == ("senoo-hand",)
    assert registry["return"].params is ReturnParams


def test_sheets_past_needs_a_consistent_bound():
    with pytest.raises(ValidationError):
        SheetsPastParams()
    with pytest.raises(ValidationError):
        SheetsPastParams(at_least=3, at_most=1)
    assert SheetsPastParams(at_most=1).x_thd_mm > 0


@pytest.mark.parametrize(
    "bad",
    [
        {"friction_mu0": 0.0},
        {"friction_mu0": 0.1, "friction_spread": 0.2},
        {"case_friction": 0.3},
        {"fingertip_friction": 0.7},
        {"friction_values": (0.3, -0.1)},
    ],
)
def test_world_refuses_unphysical_friction(bad):
    with pytest.raises(ValidationError):
        CardStackParams(**bad)


def test_task_file_errors_point_at_the_text():
    from paperhand.session import load
    from paperhand.tasks.diagnostics import TaskFileError

    with pytest.raises(TaskFileError) as error:
        load("paperhand/tasks/library/sheet_separation.yaml", {"mu0": "-0.1"})
    assert "sheet_separation.yaml:" in str(error.value)
