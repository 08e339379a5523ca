"""The shipped valley fold end to end, judged by vision and by ground truth (about 20 min of a
core: runs only with ``pytest --episodes``, which ``.ci/run`` does after the unit tests).

Whatever the fold's outcome on the seed, the run must end without a fault or a timeout; the
judge must agree with ground truth or fail closed ("cannot tell"), never pass a fold that
ground truth fails, and a distance it measures must be ground truth's; each hand must be off
the sheet for the final look; the nail's pressing must crease the paper near the line; and
the fixed part must stay where it lay (a 2 ms step with MuJoCo's refsafe on softened the
contacts and the sheet slid 43 mm). On seed 1 the fold itself fails today (docs/origami.md,
Known limitations), and the layer check reports crossings there, so neither the fold's
success nor a clean layer order is asserted here."""

import pytest

from paperhand.session import run

pytestmark = pytest.mark.episode

SEED = 1


def test_the_valley_fold_is_judged_as_ground_truth_judges_it():
    result = run("valley-fold", seed=SEED)
    truth, measured, reason = result["truth"], result["measured"], result["reason"]
    assert result["status"] in ("SUCCESS", "FAILURE"), reason
    assert "timeout" not in reason and any("apply_fold" in step
                                           for step in result["primitive_durations_s"])
    if result["status"] == "SUCCESS":
        assert truth["success"] is True, (truth["corner_error_3d_mm"], reason)
    elif truth["success"]:
        assert "cannot tell" in reason, reason  # a measured failure of a true success is wrong
    if "cannot tell" not in reason:
        error = truth["corner_error_3d_mm"]
        assert abs(measured["distance_CA_mm"] - error) <= 2.0 + 0.2 * error, (measured, error)
    assert "a finger?" not in reason, reason  # nothing stands over a marker at the final look
    assert truth["layer_checks"] > 5000
    assert truth["mesh_refined"] is not None, truth["mesh_refine_waits"]  # rows along the fold
    assert truth["mesh_refined"]["row_angle_to_fold_line_deg"] < 2.0
    assert truth["creased_edges"] >= 1 and truth["stray_creased_edges"] <= 3
    assert truth["sheet_drift_mm"] < 25.0
