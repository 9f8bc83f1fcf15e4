"""The windows and campaigns of every limit source (each controller of a study, or ``fixed``)
on one hindcast, as the tables ``ocp windows`` writes."""
from dataclasses import dataclass, field

import numpy as np

from .campaign import by_start_month, campaign_days, day_starts, days_saved
from .hindcast import steps_of
from .window_limits import fixed_workable, outside_tp_grid, study_limit, workable_steps
from .windows import weather_windows

DEFINITIONS = {
    "workable": "Hs(t) <= alpha x limiting Hs(Tp(t), heading(t)); a missing value or a gap is not workable",
    "start": "every step of [t, t + T_R) is workable, T_R = T_POP + T_C, ceil(T_R / dt) steps",
    "waiting_time": "W(t): the time from t to the first start at or after t; steps after the last start have "
                    "none and are left out",
    "monthly": "over every step of the calendar month, all years: mean, P10, P50, P90 of W (numpy's linear "
               "percentiles) and the share of steps that are starts",
    "campaign": "N operations in a row, each ceil(T_R / dt) steps from its start, started at 00:00 UTC on every "
                "day of every year; per start month P50 and P90 of the days to finish the last one",
    "limit_rule": "limiting Hs linear in Tp between the study's Tp, held beyond; relative heading folded onto "
                  "[0, 180] deg, the lower of the two neighbouring study headings, nothing workable outside "
                  "the studied headings",
}


@dataclass
class SourceResult:
    """One source's windows (and the arrays the figures draw)."""

    name: str
    workable_share: float
    windows: object
    campaign: list
    campaign_days: np.ndarray = field(repr=False)

    def as_dict(self):
        return {"workable_share": self.workable_share,
                "monthly": [m.as_dict() for m in self.windows.months],
                "campaign_by_start_month": [c.as_dict() for c in self.campaign]}


def masks(windows, hindcast, table, alpha):
    """{source name: workable mask} for the study's controllers (``table``) or the fixed limit."""
    if windows.limit is not None:
        return {"fixed": fixed_workable(hindcast, windows.limit, alpha, windows.duration_h)}
    return {c: workable_steps(hindcast, study_limit(table, c, windows, hindcast), alpha, windows.duration_h)
            for c in table.controllers}


def run_windows(windows, hindcast, table=None):
    """{source: SourceResult} and the summary tables of ``windows`` (a WindowsConfig) on ``hindcast``."""
    alpha = _alpha(windows, table)
    step_h = hindcast.step_s / 3600.0
    m = steps_of(windows.reference_h, hindcast.step_s)
    months = hindcast.months
    times = hindcast.times
    day0 = day_starts(times, hindcast.step_s)
    results = {}
    for name, work in masks(windows, hindcast, table, alpha).items():
        win = weather_windows(work, m, step_h, months)
        days = campaign_days(win, windows.campaign.operations, day0, step_h)
        results[name] = SourceResult(name, float(work.mean()), win, by_start_month(days, months[day0]), days)
    return results, _summary(windows, hindcast, table, alpha, m, results)


def _alpha(windows, table):
    """The operation's alpha (a number or an AlphaTable): its own, else the study's, else 1."""
    if windows.alpha is not None:
        return windows.alpha
    if windows.alpha_table is not None:
        return windows.alpha_table
    return table.alpha_factor if table is not None and windows.limit is None else 1.0


def _baseline(windows, results):
    if windows.campaign.baseline is not None:
        return windows.campaign.baseline
    return next((n for n, r in results.items() if any(c.p50_days is not None for c in r.campaign)), None)


def _summary(windows, hindcast, table, alpha, m, results):
    baseline = _baseline(windows, results)
    saved = {n: days_saved(results[baseline].campaign, r.campaign)
             for n, r in results.items() if baseline is not None and n != baseline}
    out = {"sources": list(results), "definitions": DEFINITIONS,
           "operation": {"t_pop_h": windows.duration_h, "t_c_h": windows.contingency_h,
                         "t_r_h": windows.reference_h, "steps": m,
                         "alpha": alpha if isinstance(alpha, float) else alpha.model_dump(),
                         "heading": windows.heading, "heading_deg": windows.heading_deg},
           "limit": ("fixed " + windows.limit.model_dump_json()) if windows.limit is not None else "study",
           "hindcast": hindcast.describe(),
           "campaign": {"operations": windows.campaign.operations, "baseline": baseline,
                        "days_saved_against_baseline": saved},
           "windows": {n: r.as_dict() for n, r in results.items()}}
    if table is not None and windows.limit is None:
        out["steps_outside_study_tp_share"] = outside_tp_grid(table, hindcast)
        out["study_tp_s"] = [float(t) for t in table.tp_s]
    return out


def csv_rows(summary):
    """windows.csv: one row per month and source."""
    rows = []
    for name, res in summary["windows"].items():
        for w, c in zip(res["monthly"], res["campaign_by_start_month"]):
            rows.append({"source": name, "month": w["month"], "mean_wait_h": w["mean_h"], "p10_wait_h": w["p10_h"],
                         "p50_wait_h": w["p50_h"], "p90_wait_h": w["p90_h"],
                         "start_probability": w["start_probability"], "campaign_p50_days": c["p50_days"],
                         "campaign_p90_days": c["p90_days"], "campaigns_unfinished": c["unfinished"]})
    return rows


MONTHS = ("Jan", "Feb", "Mar", "Apr", "May", "Jun", "Jul", "Aug", "Sep", "Oct", "Nov", "Dec")


def format_summary(summary):
    op = summary["operation"]
    lines = [f"windows: T_POP {op['t_pop_h']:g} h + T_C {op['t_c_h']:g} h ({op['steps']} steps), heading "
             f"{op['heading']}, on {summary['hindcast']['start_utc'][:10]} .. {summary['hindcast']['end_utc'][:10]}",
             "P50 waiting time [h] per month: " + " ".join(f"{m:>5}" for m in MONTHS)]
    for name, res in summary["windows"].items():
        cells = " ".join("    -" if w["p50_h"] is None else f"{w['p50_h']:5.0f}" for w in res["monthly"])
        lines.append(f"  {name:>8}: {' ' * 22}{cells}")
    camp = summary["campaign"]
    for name, rows in camp["days_saved_against_baseline"].items():
        cells = " ".join("    -" if r["p50_days"] is None else f"{r['p50_days']:5.1f}" for r in rows)
        lines.append(f"  {name} saves against {camp['baseline']} on {camp['operations']} operations, P50 days: "
                     f"{cells}")
    return "\n".join(lines)
