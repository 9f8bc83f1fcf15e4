"""A campaign: N operations in a row, each taking its reference period T_R (m steps) once a
window opens, started at 00:00 UTC on every day of every year of the series.

The walk is the same for every start day at once: from step i, the next operation starts at
the first start at or after i (``Windows.next_start``) and ends m steps later, where the
next one waits for its window. A campaign that runs past the series' end has no duration
and is left out (counted).
"""
from dataclasses import dataclass

import numpy as np


def campaign_days(windows, n_operations, start_steps, step_h):
    """Days from each start step until the last of ``n_operations`` ends (NaN: past the end)."""
    nxt, m = windows.next_start, windows.steps_per_operation
    n = nxt.size
    at = np.asarray(start_steps, dtype=np.int64)
    done = np.zeros(at.size, dtype=bool)
    for _ in range(n_operations):
        ok = ~done & (at < n)
        began = np.full(at.size, n, dtype=np.int64)
        began[ok] = nxt[at[ok]]
        done |= began >= n
        at = np.where(done, n, began + m)
    done |= at > n
    days = (at - np.asarray(start_steps)) * step_h / 24.0
    return np.where(done, np.nan, days.astype(float))


def day_starts(times, step_s):
    """The steps at 00:00 of every day of the series (the grid must hold the midnight)."""
    seconds = (times - times.astype("datetime64[D]")).astype(np.int64)
    return np.flatnonzero(seconds == 0) if step_s <= 86400 else np.arange(times.size)


@dataclass(frozen=True)
class CampaignMonth:
    """Per start month: P50 and P90 of the days to finish (None: no campaign finished)."""

    month: int
    p50_days: float | None
    p90_days: float | None
    campaigns: int
    unfinished: int

    def as_dict(self):
        return {"month": self.month, "p50_days": self.p50_days, "p90_days": self.p90_days,
                "campaigns": self.campaigns, "unfinished": self.unfinished}


def by_start_month(days, months):
    out = []
    for month in range(1, 13):
        d = days[months == month]
        known = d[np.isfinite(d)]
        p50, p90 = (float(v) for v in np.percentile(known, (50, 90))) if known.size else (None, None)
        out.append(CampaignMonth(month, p50, p90, int(d.size), int(d.size - known.size)))
    return out


def days_saved(baseline, other):
    """Per month, the baseline's P50 and P90 minus the other's (days; None where either is)."""
    def minus(a, b):
        return None if a is None or b is None else a - b
    return [{"month": b.month, "p50_days": minus(b.p50_days, o.p50_days), "p90_days": minus(b.p90_days, o.p90_days)}
            for b, o in zip(baseline, other)]
