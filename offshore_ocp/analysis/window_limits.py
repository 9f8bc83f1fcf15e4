"""The workable steps of a hindcast under one limit source: a controller of a finished study
(its limiting Hs read by ``limit_rule.py`` at each step's Tp and heading) or a fixed Hs.

A step is workable when Hs(t) <= alpha x limiting Hs(Tp(t), heading(t)) and none of the values
it needs is missing. ``alpha`` is one number or a table (``schema/windows.py``'s AlphaTable):
its row the first whose T_POP bound is at least the operation's, linear in the limiting Hs
along the row, held at its ends.
"""
from dataclasses import dataclass

import numpy as np

from ..schema.windows import AlphaTable
from .limit_rule import limit_in_heading, limit_in_tp

TOLERANCE_M = 1e-9         # Hs given to 0.1 m and a limit given to 0.5 m: a tie is workable


@dataclass(frozen=True)
class StudyTable:
    """The limiting Hs of a finished study: ``limits[controller]`` is (n_headings, n_tp), 0
    where not even the grid's lowest Hs passed."""

    controllers: tuple
    headings_deg: np.ndarray
    tp_s: np.ndarray
    limits: dict
    alpha_factor: float

    @classmethod
    def from_summary(cls, summary):
        heads = [float(h) for h in summary["headings_deg"]]
        tps = [float(t) for t in summary["tp_s"]]
        table = summary["limiting_hs_m"]
        limits = {c: np.array([[table[c][f"{h:g}"][f"{t:g}"] or 0.0 for t in tps] for h in heads])
                  for c in summary["controllers"]}
        return cls(tuple(summary["controllers"]), np.array(heads), np.array(tps), limits,
                   float(summary.get("alpha_factor", 1.0)))


def alpha_of(alpha, duration_h, limit_m):
    """alpha at each step's limiting Hs ``limit_m``."""
    if not isinstance(alpha, AlphaTable):
        return np.full(limit_m.shape, float(alpha))
    row = next(i for i, t in enumerate(alpha.t_pop_h) if t >= duration_h - 1e-9)
    return np.interp(limit_m, alpha.hs_m, alpha.values[row])


def relative_headings(windows, hindcast):
    """The relative heading per step (deg; NaN where the wave direction is missing)."""
    n = hindcast.hs_m.size
    if windows.heading == "relative":
        return np.full(n, float(windows.heading_deg))
    # head seas (180) when the waves come from where the bow points
    return np.mod(hindcast.direction_deg + 180.0 - windows.heading_deg, 360.0)


def study_limit(table, controller, windows, hindcast):
    """The limiting Hs of ``controller`` at every step (NaN where a value it needs is missing)."""
    tp = np.where(np.isfinite(hindcast.tp_s), hindcast.tp_s, table.tp_s[0])
    per_heading = np.array([limit_in_tp(table.tp_s, row, tp) for row in table.limits[controller]])
    if windows.heading == "best":
        limit = per_heading.max(axis=0)
    else:
        heading = relative_headings(windows, hindcast)
        limit = limit_in_heading(table.headings_deg, per_heading, np.where(np.isfinite(heading), heading, 180.0))
        limit = np.where(np.isfinite(heading), limit, np.nan)
    return np.where(np.isfinite(hindcast.tp_s), limit, np.nan)


def workable_steps(hindcast, limit_m, alpha, duration_h):
    """The bool mask Hs <= alpha x limit (a missing value is not workable)."""
    ok = np.isfinite(limit_m) & np.isfinite(hindcast.hs_m)
    limit = np.where(ok, limit_m, 0.0)
    operational = alpha_of(alpha, duration_h, limit) * limit
    with np.errstate(invalid="ignore"):
        return ok & (hindcast.hs_m <= operational + TOLERANCE_M)


def fixed_workable(hindcast, limit, alpha, duration_h):
    """The steps under a fixed limit: Hs <= alpha x hs_m and, if given, Tp in its range."""
    work = workable_steps(hindcast, np.full(hindcast.hs_m.size, limit.hs_m), alpha, duration_h)
    if limit.tp_s is not None:
        with np.errstate(invalid="ignore"):
            work &= (hindcast.tp_s >= limit.tp_s[0]) & (hindcast.tp_s <= limit.tp_s[1])
    return work


def outside_tp_grid(table, hindcast):
    """The share of the steps whose Tp lies outside the study's Tp grid (their limit is held)."""
    tp = hindcast.tp_s[np.isfinite(hindcast.tp_s)]
    return float(np.mean((tp < table.tp_s[0]) | (tp > table.tp_s[-1]))) if tp.size else 0.0
