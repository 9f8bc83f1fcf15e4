"""The limiting Hs between a study's Tp and headings, and the workable steps it gives."""
import numpy as np
import pytest

from offshore_ocp.analysis.hindcast import Hindcast
from offshore_ocp.analysis.limit_rule import fold_heading, limit_in_heading, limit_in_tp
from offshore_ocp.analysis.window_limits import StudyTable, alpha_of, study_limit, workable_steps
from offshore_ocp.schema.windows import AlphaTable, WindowsConfig


def test_tp_is_linear_between_the_grid_and_held_beyond():
    np.testing.assert_allclose(limit_in_tp([6, 10], [1.0, 3.0], [4, 6, 8, 10, 20]), [1, 1, 2, 3, 3])


def test_headings_fold_about_the_centre_plane():
    np.testing.assert_allclose(fold_heading([0, 90, 180, 210, 270, -150, 540]), [0, 90, 180, 150, 90, 150, 180])


def test_between_two_headings_the_lower_limit_and_nothing_outside():
    heads = [180, 150, 120, 90]
    limits = np.array([[4.0], [3.0], [3.5], [2.0]]) * np.ones((4, 7))
    h = np.array([180, 165, 150, 135, 100, 60, 200])
    got = limit_in_heading(heads, limits, h)
    # 165 between 180 (4) and 150 (3): 3; 135 between 150 and 120: 3; 100: 2; 60 is outside
    # the studied 90-180: 0; 200 folds to 160: 3
    np.testing.assert_allclose(got, [4, 3, 3, 3, 2, 0, 3])


def _series(hs, tp, direction=None):
    return Hindcast(np.datetime64("2000-01-01T00:00:00"), 3600.0, np.array(hs, float), np.array(tp, float),
                    None if direction is None else np.array(direction, float), "test", "", 0)


TABLE = StudyTable(("a",), np.array([180.0, 90.0]), np.array([6.0, 10.0]),
                   {"a": np.array([[2.0, 4.0], [1.0, 1.0]])}, 1.0)


def test_the_heading_policies():
    sea = _series([1.5, 1.5, 1.5, 1.5], [8, 8, 8, np.nan], [0, 90, 180, 0])
    best = study_limit(TABLE, "a", WindowsConfig(duration_h=1), sea)
    np.testing.assert_allclose(best[:3], [3, 3, 3])                  # head seas at Tp 8: (2 + 4) / 2
    assert np.isnan(best[3])                                         # Tp missing
    rel = study_limit(TABLE, "a", WindowsConfig(duration_h=1, heading="relative", heading_deg=120), sea)
    np.testing.assert_allclose(rel[:3], [1, 1, 1])                   # between 90 and 180: the lower
    # the bow to the north: waves from the north are head seas, from the east beam seas,
    # from the south following seas (outside the study)
    geo = study_limit(TABLE, "a", WindowsConfig(duration_h=1, heading="geographic", heading_deg=0), sea)
    np.testing.assert_allclose(geo[:3], [3, 1, 0])
    work = workable_steps(sea, geo, 1.0, 1.0)
    np.testing.assert_array_equal(work, [True, False, False, False])


def test_alpha_table_row_by_t_pop_and_linear_in_hs():
    table = AlphaTable(t_pop_h=[12, 24], hs_m=[1, 4], values=[[0.8, 0.9], [0.6, 0.7]])
    np.testing.assert_allclose(alpha_of(table, 12, np.array([0.5, 2.5, 6])), [0.8, 0.85, 0.9])
    np.testing.assert_allclose(alpha_of(table, 13, np.array([1.0])), [0.6])
    assert alpha_of(0.75, 12, np.ones(2)).tolist() == [0.75, 0.75]


@pytest.mark.parametrize("keys, message", [
    ({"heading": "relative"}, "heading_deg: required"),
    ({"heading_deg": 10}, "heading_deg: only with heading"),
    ({"alpha_table": {"t_pop_h": [6], "hs_m": [1], "values": [[0.8]]}}, "shorter than duration_h"),
    ({"alpha_table": {"t_pop_h": [24], "hs_m": [1, 2], "values": [[0.8]]}}, "row 1 has 1 values"),
    ({"alpha": 0.8, "alpha_table": {"t_pop_h": [24], "hs_m": [1], "values": [[0.8]]}}, "not both"),
    ({"alpha": 1.5}, "alpha"),
    ({"duration_h": True}, "duration_h"),
])
def test_bad_windows_blocks_are_refused(keys, message):
    with pytest.raises(ValueError, match=message):
        WindowsConfig(**{"duration_h": 12, **keys})
