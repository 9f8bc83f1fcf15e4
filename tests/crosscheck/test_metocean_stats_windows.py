"""The weather windows against metocean-stats (MET Norway), an engine nobody here wrote:
its ``weather_window_length`` and ``table_monthly_weather_window`` on the shipped NORA10
series with a fixed Hs limit, T_POP of 6, 12, 24 and 48 h, every month.

The conventions that differ (docs/windows.md):

1. metocean-stats counts a step workable when Hs < threshold; here Hs <= limit. The limit
   2.05 m lies between the series' 0.1 m steps, so no step ties.
2. It reports (W + T_POP) / 24 in days, W the waiting time: the wait plus the operation.
3. The first value of its list of waiting times is the first start's index in steps, not
   hours (``wt.append(diff)`` before the loop that multiplies by the time step); every other
   value is W in hours. That changes only January's statistics, by at most one step.
4. Both leave out the steps after the last start; both take numpy's linear percentiles.

With 2 and 3 applied to the project's W the statistics are equal to 1e-9 days; without 3,
within one time step (0.125 days).
"""
import numpy as np
import pytest

pytestmark = pytest.mark.slow          # metocean-stats walks the 64,280 steps in Python, once per month

pd = pytest.importorskip("pandas", reason="the metocean-stats crosscheck needs pandas: pip install '.[crosscheck]'")
pytest.importorskip("metocean_stats", reason="the crosscheck needs metocean-stats: pip install '.[crosscheck]'")

from metocean_stats.stats.general import weather_window_length  # noqa: E402
from metocean_stats.tables.general import table_monthly_weather_window  # noqa: E402

from offshore_ocp.analysis.hindcast import read_hindcast  # noqa: E402
from offshore_ocp.analysis.windows_run import run_windows  # noqa: E402
from offshore_ocp.schema.windows import WindowsConfig  # noqa: E402

LIMIT_M = 2.05
DURATIONS_H = (6, 12, 24, 48)
STEP_H = 3.0


@pytest.fixture(scope="module")
def series():
    h = read_hindcast()
    # conventions 1 and 4 need no tie at the limit and no gap (metocean-stats counts rows, not times)
    assert not np.any(np.isclose(h.hs_m, LIMIT_M, rtol=0, atol=1e-6)) and h.gaps == 0 and not h.missing.any()
    return h, pd.Series(h.hs_m, index=pd.DatetimeIndex(h.times))


def ours(h, duration_h):
    cfg = WindowsConfig(duration_h=duration_h, limit={"hs_m": LIMIT_M})
    results, summary = run_windows(cfg, h)
    return results["fixed"].windows, summary["windows"]["fixed"]["monthly"]


def their_convention(win, months):
    """The project's W (h) turned into metocean-stats' list: + T_POP, in days, first value in steps."""
    known = np.isfinite(win.wait_h)
    wt = win.wait_h[known].copy()
    wt[0] = wt[0] / STEP_H
    return wt, months[known]


@pytest.mark.parametrize("duration_h", DURATIONS_H)
def test_monthly_waiting_times_equal_weather_window_length(series, duration_h):
    h, s = series
    win, monthly = ours(h, duration_h)
    wt, months = their_convention(win, h.months)
    days = (wt + duration_h) / 24.0
    for m in range(1, 13):
        mean, p10, p50, p90 = (float(v) for v in weather_window_length(s, LIMIT_M, duration_h, STEP_H, month=m))
        sel = days[months == m]
        np.testing.assert_allclose([sel.mean(), *np.percentile(sel, (10, 50, 90))], [mean, p10, p50, p90],
                                   rtol=0, atol=1e-9, err_msg=f"month {m}, T_POP {duration_h} h")
        # the project's own statistics, without convention 3: within one time step
        row = monthly[m - 1]
        mine = [(row[k] + duration_h) / 24.0 for k in ("mean_h", "p10_h", "p50_h", "p90_h")]
        np.testing.assert_allclose(mine, [mean, p10, p50, p90], rtol=0, atol=STEP_H / 24.0 + 1e-9,
                                   err_msg=f"month {m}, T_POP {duration_h} h")
        if m > 1:                  # convention 3 touches January only
            np.testing.assert_allclose(mine, [mean, p10, p50, p90], rtol=0, atol=1e-9)


@pytest.mark.parametrize("duration_h", DURATIONS_H)
def test_the_monthly_table_equals_to_its_rounding(series, duration_h):
    h, s = series
    _, monthly = ours(h, duration_h)
    table = table_monthly_weather_window(pd.DataFrame({"HS": s}), ["HS"], [LIMIT_M], duration_h, STEP_H)
    for m, name in enumerate(table.columns):
        row = monthly[m]
        for key, label in (("mean_h", "Mean"), ("p10_h", "P10"), ("p50_h", "P50"), ("p90_h", "P90")):
            # the table rounds to 0.1 day; January may differ by convention 3 (one step)
            tol = 0.05 + 1e-9 + (STEP_H / 24.0 if m == 0 else 0.0)
            assert (row[key] + duration_h) / 24.0 == pytest.approx(table.loc[label, name], abs=tol), (name, label)
