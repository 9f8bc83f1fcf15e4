"""The operability table of a study and the workability it gives on a scatter diagram.

``limiting_hs_m[controller][heading][tp]``: the largest Hs of the grid up to which every
cell of the column passed (None: not even the lowest); ``operational_hs_m``: alpha x that
(DNV-ST-N001); ``workability_pct[controller][heading]``: the share of the diagram's time in
the cells under the operational limit (``operability/scatter.py``), and ``["best_heading"]``:
a cell counting when it is workable at any of the study's headings (the vessel turning to
the best relative heading for each sea state).
"""
import numpy as np

from .scatter import workable
from .study import judge


def label(value):
    return f"{value:g}"


def table(cfg, run):
    op = cfg.operability
    limits = {c: {label(h): {label(t): run.searches[(c, float(h), float(t))].limiting_hs_m for t in op.tp_s}
                  for h in op.headings_deg} for c in op.controllers}
    operational = {c: {h: {t: (None if v is None else op.alpha_factor * v) for t, v in row.items()}
                       for h, row in by_h.items()} for c, by_h in limits.items()}
    return limits, operational


def masks(cfg, run, diagram):
    """{controller: {heading label: workable cell mask}} on ``diagram``."""
    op = cfg.operability
    out = {}
    for c in op.controllers:
        out[c] = {}
        for h in op.headings_deg:
            hs = [run.searches[(c, float(h), float(t))].limiting_hs_m or 0.0 for t in op.tp_s]
            out[c][label(h)] = workable(diagram, op.tp_s, hs, op.alpha_factor)
    return out


def workability_pct(cfg, run, diagram):
    total = diagram.total
    out = {}
    for c, by_heading in masks(cfg, run, diagram).items():
        out[c] = {h: float(100.0 * diagram.probability[m].sum() / total) for h, m in by_heading.items()}
        best = np.logical_or.reduce(list(by_heading.values()))
        out[c]["best_heading"] = float(100.0 * diagram.probability[best].sum() / total)
    return out


def case_rows(cfg, run, statistics):
    """The rows of cases.csv, sorted by controller, heading, Tp, Hs, seed."""
    from .study import criteria_of
    criteria = criteria_of(cfg.operability)
    rows = []
    for case in sorted(run.records):
        record = run.records[case]
        passed, failed = judge(record, criteria)
        stats = record.get("statistics") or {}
        rows.append({"hs_m": case.hs_m, "tp_s": case.tp_s, "heading_deg": case.heading_deg, "seed": case.seed,
                     "controller": case.controller, **{s: stats.get(s, float("nan")) for s in statistics},
                     "passed": passed, "failed_criteria": ";".join(failed), "error": record.get("error") or "",
                     "wall_time_s": record.get("wall_time_s"), "worker": record.get("worker", "")})
    return rows


def per_case_time(run):
    """Median wall time of a case, per controller, s."""
    times = {}
    for case, record in run.records.items():
        t = record.get("wall_time_s")
        if t is not None and np.isfinite(t):
            times.setdefault(case.controller, []).append(t)
    return {c: float(np.median(v)) for c, v in sorted(times.items())}


def summary(cfg, run, diagram, executor, grid_cases):
    op = cfg.operability
    limits, operational = table(cfg, run)
    failed = sum(1 for r in run.records.values() if r.get("error"))
    return {
        "device": cfg.device, "controllers": list(op.controllers), "headings_deg": list(op.headings_deg),
        "tp_s": list(op.tp_s), "hs_m": list(op.hs_m), "seeds": list(op.seeds), "duration_s": op.duration_s,
        "search": op.search, "alpha_factor": op.alpha_factor,
        "criteria": {k: c.model_dump() for k, c in op.criteria.items()},
        "limiting_hs_m": limits, "operational_hs_m": operational,
        "workability_pct": workability_pct(cfg, run, diagram),
        "scatter": {"source": diagram.source, "total_probability_pct": 100.0 * diagram.total,
                    "hs_edges_m": diagram.hs_edges_m, "tp_edges_s": diagram.tp_edges_s},
        "cases_total": len(run.records), "cases_computed": run.computed, "cases_reused": run.reused,
        "cases_failed": failed, "cases_of_the_full_grid": grid_cases, "rounds": run.rounds,
        "cases_by_controller": {c: sum(1 for k in run.records if k.controller == c) for c in op.controllers},
        "wall_time_s": run.wall_time_s, "workers": executor.workers, "executor": executor.description,
        "per_case_wall_time_s": per_case_time(run),
    }


def format_summary(s):
    lines = [f"{s['cases_total']} cases ({s['cases_computed']} run, {s['cases_reused']} reused, "
             f"{s['cases_failed']} failed) in {s['wall_time_s']:.1f} s on {s['executor']}"]
    for c, by_h in s["limiting_hs_m"].items():
        lines.append(f"{c}: limiting Hs [m] per Tp " + " ".join(f"{t}" for t in next(iter(by_h.values()))))
        for h, row in by_h.items():
            cells = " ".join("  -" if v is None else f"{v:3g}" for v in row.values())
            lines.append(f"  heading {h:>4} deg: {cells}   workability {s['workability_pct'][c][h]:.1f} %")
        lines.append(f"  best heading per sea state: workability {s['workability_pct'][c]['best_heading']:.1f} %")
    return "\n".join(lines)
