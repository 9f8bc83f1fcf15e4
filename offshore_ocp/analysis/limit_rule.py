"""The limiting Hs of a study between its grid points: one rule for the workability on a
scatter diagram and for the weather windows on a hindcast.

- In Tp: linear between the study's Tp values, the end values held beyond them (a sea state
  slightly shorter or longer than the grid is judged by the nearest column; how much of a
  series lies outside the grid is reported with the windows, so the reader sees what rests
  on it).
- In heading: the relative heading is folded onto [0, 180] deg (a vessel symmetric about its
  centre plane: 150 and 210 are the same sea); between two study headings it takes the lower
  of their limits, the one that is not better than the truth whatever lies between; outside
  the studied range of headings nothing is workable (no case says otherwise).
"""
import numpy as np


def limit_in_tp(tp_grid_s, limits_m, tp_s):
    """The limiting Hs at ``tp_s`` (any shape) of a column of limits over ``tp_grid_s``."""
    return np.interp(tp_s, np.asarray(tp_grid_s, float), np.asarray(limits_m, float))


def fold_heading(heading_deg):
    """A relative heading folded onto [0, 180] deg (180: head seas, 0: following)."""
    h = np.mod(np.asarray(heading_deg, float), 360.0)
    return np.where(h > 180.0, 360.0 - h, h)


def limit_in_heading(headings_deg, limits_m, heading_deg):
    """The limiting Hs at relative headings ``heading_deg`` (n,) of ``limits_m`` (n_headings, n),
    each study heading's limit at each of the n points."""
    folded = fold_heading(headings_deg)
    order = np.argsort(folded, kind="stable")
    grid, rows = folded[order], np.asarray(limits_m, float)[order]
    unique = np.unique(grid)
    table = np.array([rows[grid == g].min(axis=0) for g in unique])  # two headings folding together
    h = fold_heading(heading_deg)
    tol = 1e-9
    upper = np.clip(np.searchsorted(unique, h - tol, side="left"), 0, unique.size - 1)
    lower = np.clip(np.searchsorted(unique, h + tol, side="right") - 1, 0, unique.size - 1)
    cols = np.arange(h.size)
    out = np.minimum(table[lower, cols], table[upper, cols])
    outside = (h < unique[0] - tol) | (h > unique[-1] + tol)
    return np.where(outside, 0.0, out)
