"""Weather windows on a series of workable steps: when an operation can start and how long
one waits for that, month by month.

Definitions (docs/windows.md), on a series of constant step dt:

- an operation of reference period T_R = T_POP + T_C needs m = ceil(T_R / dt) steps;
- it can start at step t when the steps t, t + 1, ..., t + m - 1 are all workable (a missing
  step is not; the series' end is not, so the last m - 1 steps are no start);
- the waiting time W(t) is the time from t to the first start at or after t (0 at a start);
  a step after the series' last start has no W and is left out of the statistics;
- per calendar month (all years): the mean, P10, P50 and P90 of W over the month's steps
  (percentiles as numpy's default: linear between order statistics) and the share of the
  month's steps that are starts (the probability that an operation can start at a random time).

Both are run-length computations: the index of the next unworkable step (for the run of
workable steps from t) and of the next start (for W) are reversed running minima.
"""
from dataclasses import dataclass

import numpy as np

PERCENTILES = (10, 50, 90)


def next_index(flags):
    """For every i, the smallest j >= i with ``flags[j]``, else ``len(flags)``."""
    n = flags.size
    idx = np.where(flags, np.arange(n), n)
    return np.minimum.accumulate(idx[::-1])[::-1]


def starts(workable, m):
    """The steps at which ``m`` workable steps in a row begin."""
    run_end = next_index(~workable)                 # first unworkable step at or after i
    return run_end - np.arange(workable.size) >= m


def waiting_steps(start):
    """W(t) in steps (float, NaN where no start follows t) and the index of that start."""
    nxt = next_index(start)
    wait = (nxt - np.arange(start.size)).astype(float)
    wait[nxt == start.size] = np.nan
    return wait, nxt


@dataclass(frozen=True)
class MonthStats:
    """One calendar month's statistics of W (hours; None: no step of the month has a W)."""

    month: int
    mean_h: float | None
    p10_h: float | None
    p50_h: float | None
    p90_h: float | None
    start_probability: float
    steps: int
    steps_without_start_after: int

    def as_dict(self):
        return {"month": self.month, "mean_h": self.mean_h, "p10_h": self.p10_h, "p50_h": self.p50_h,
                "p90_h": self.p90_h, "start_probability": self.start_probability, "steps": self.steps,
                "steps_without_start_after": self.steps_without_start_after}


def monthly(wait_h, start, months):
    """The twelve :class:`MonthStats` of waiting times ``wait_h`` (NaN: none) and starts."""
    out = []
    for month in range(1, 13):
        sel = months == month
        w = wait_h[sel]
        known = w[np.isfinite(w)]
        if known.size:
            p10, p50, p90 = (float(v) for v in np.percentile(known, PERCENTILES))
            mean = float(known.mean())
        else:
            mean = p10 = p50 = p90 = None
        share = float(start[sel].mean()) if sel.any() else 0.0
        out.append(MonthStats(month, mean, p10, p50, p90, share, int(sel.sum()), int(w.size - known.size)))
    return out


@dataclass(frozen=True)
class Windows:
    """The windows of one limit source on one series."""

    start: np.ndarray          # bool per step
    wait_h: np.ndarray         # W per step, h (NaN: no start follows)
    next_start: np.ndarray     # index of the first start at or after each step (n: none)
    steps_per_operation: int
    months: list               # of MonthStats


def weather_windows(workable, m, step_h, months):
    """The :class:`Windows` of a bool series ``workable`` for operations of ``m`` steps."""
    start = starts(workable, m)
    wait, nxt = waiting_steps(start)
    wait_h = wait * step_h
    return Windows(start, wait_h, nxt, m, monthly(wait_h, start, months))
