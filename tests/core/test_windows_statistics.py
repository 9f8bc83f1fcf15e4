"""Weather windows, waiting times and campaigns against hand-computed series, and the
vectorised run lengths against a direct loop over the definition."""
import numpy as np
import pytest

from offshore_ocp.analysis.campaign import by_start_month, campaign_days, days_saved
from offshore_ocp.analysis.windows import monthly, starts, waiting_steps, weather_windows

# dt = 3 h, operations of 2 steps (6 h)
WORKABLE = np.array([1, 1, 0, 1, 1, 1, 0, 0, 1, 1], dtype=bool)


def test_starts_and_waiting_times_by_hand():
    start = starts(WORKABLE, 2)
    # a start needs 2 workable steps from it; the last step has no step after it
    np.testing.assert_array_equal(start, [1, 0, 0, 1, 1, 0, 0, 0, 1, 0])
    wait, nxt = waiting_steps(start)
    np.testing.assert_array_equal(wait[:-1] * 3.0, [0, 6, 3, 0, 0, 9, 6, 3, 0])
    assert np.isnan(wait[-1])                      # no start follows the last step
    np.testing.assert_array_equal(nxt, [0, 3, 3, 3, 4, 8, 8, 8, 8, 10])


def test_one_step_operations_start_at_every_workable_step():
    np.testing.assert_array_equal(starts(WORKABLE, 1), WORKABLE)
    assert not starts(WORKABLE, 4).any()           # no 4 workable steps in a row


def test_monthly_statistics_by_hand():
    months = np.array([1] * 5 + [2] * 5)
    win = weather_windows(WORKABLE, 2, 3.0, months)
    jan, feb = win.months[0], win.months[1]
    # January: W = 0, 6, 3, 0, 0 h; starts at 3 of 5 steps
    assert jan.mean_h == pytest.approx(9 / 5)
    assert jan.p50_h == 0.0 and jan.p90_h == pytest.approx(np.percentile([0, 6, 3, 0, 0], 90))
    assert jan.start_probability == pytest.approx(3 / 5)
    # February: W = 9, 6, 3, 0 h and one step with none (left out)
    assert feb.mean_h == pytest.approx(4.5) and feb.p50_h == pytest.approx(4.5)
    assert feb.p10_h == pytest.approx(0.9) and feb.steps_without_start_after == 1
    assert feb.start_probability == pytest.approx(1 / 5)
    assert win.months[2].mean_h is None and win.months[2].steps == 0


def test_a_month_without_a_start_after_it_has_no_statistics():
    stats = monthly(np.full(4, np.nan), np.zeros(4, bool), np.array([3, 3, 3, 3]))
    assert stats[2].p50_h is None and stats[2].start_probability == 0.0


def test_campaigns_by_hand():
    win = weather_windows(WORKABLE, 2, 3.0, np.ones(10, int))
    days = campaign_days(win, 2, [0, 1, 5], 3.0)
    # from 0: ops at 0-2 and 3-5 -> 5 steps; from 1: 3-5 and 8-10 -> 9 steps; from 5: the
    # second operation would start past the end
    np.testing.assert_allclose(days[:2], [5 * 3 / 24, 9 * 3 / 24])
    assert np.isnan(days[2])
    one = campaign_days(win, 1, [0, 1, 2, 5, 9], 3.0)
    np.testing.assert_allclose(one[:4] * 24 / 3, [2, 4, 3, 5])
    assert np.isnan(one[4])


def test_campaign_months_and_days_saved():
    days = np.array([1.0, 2.0, 3.0, np.nan, 10.0])
    months = np.array([1, 1, 1, 1, 2])
    rows = by_start_month(days, months)
    assert rows[0].p50_days == 2.0 and rows[0].unfinished == 1 and rows[0].campaigns == 4
    assert rows[1].p90_days == 10.0 and rows[2].p50_days is None
    faster = by_start_month(days / 2, months)
    saved = days_saved(rows, faster)
    assert saved[0]["p50_days"] == pytest.approx(1.0) and saved[1]["p90_days"] == pytest.approx(5.0)
    assert saved[2]["p50_days"] is None


def _loop_reference(workable, m):
    """The definitions, one step at a time."""
    n = workable.size
    start = np.array([t + m <= n and workable[t:t + m].all() for t in range(n)])
    wait = np.full(n, np.nan)
    for t in range(n):
        later = np.flatnonzero(start[t:])
        if later.size:
            wait[t] = later[0]
    return start, wait


@pytest.mark.parametrize("m", [1, 2, 4, 8, 16])
def test_vectorised_windows_equal_the_loop_on_a_random_series(m):
    rng = np.random.default_rng(m)
    workable = rng.random(3000) < 0.8
    start_ref, wait_ref = _loop_reference(workable, m)
    start = starts(workable, m)
    wait, _ = waiting_steps(start)
    np.testing.assert_array_equal(start, start_ref)
    np.testing.assert_array_equal(np.isnan(wait), np.isnan(wait_ref))
    np.testing.assert_array_equal(wait[~np.isnan(wait)], wait_ref[~np.isnan(wait_ref)])


def test_vectorised_campaign_equals_a_walk_step_by_step():
    rng = np.random.default_rng(7)
    workable = rng.random(2000) < 0.7
    win = weather_windows(workable, 3, 1.0, np.ones(2000, int))
    start_ref, _ = _loop_reference(workable, 3)
    begin = np.arange(0, 1900, 37)
    days = campaign_days(win, 5, begin, 1.0)
    for b, d in zip(begin, days):
        t, ok = b, True
        for _ in range(5):
            while t < 2000 and not start_ref[t]:
                t += 1
            if t >= 2000:
                ok = False
                break
            t += 3
        assert (np.isnan(d) and not ok) or d == pytest.approx((t - b) / 24.0)
