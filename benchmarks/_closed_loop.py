"""Pieces the closed-loop benchmarks (mpc_aframe.py, mpc_jib_crane.py) share: the MPC's
figures copied from a summary, the solver and solve-time cells of their tables, the
results' JSON."""
from pathlib import Path

from offshore_ocp.io.results import write_json

SOLVER_KEYS = ("solve_time_ms", "prediction_time_ms", "iterations", "failed_solves", "fallbacks_to_last_plan",
               "build_time_s", "largest_limiter_correction", "planning_solve_time_s", "hessian")
NOTES = ["Open loop: the drives planned with the sea known on the nominal plant (perfect-preview "
         "receding horizon, no delay, no noise), replayed without feedback.",
         "Solve times are wall-clock per 10 Hz step of the NLP solver call alone (the predictor "
         "and the delay carry-forward are outside). fatrop runs on the exact Hessian (its CasADi "
         "interface takes no Hessian function)."]
SOLVER_HEADER = "solve median [ms] | solve p99 [ms] | max [ms] | iterations (median/max) | failed solves | build [s] |"


def solver_fields(summary):
    """The MPC's figures of an ``ocp simulate`` summary (none for the other controllers)."""
    return {k: summary[k] for k in SOLVER_KEYS if k in summary}


def solve_time_note(row):
    t = row.get("solve_time_ms")
    return f", solve median {t['median']:.2f} ms p99 {t['p99']:.2f} ms" if t else ""


def solver_cell(row):
    return "-" if not row["solver"] else row["solver"] + (f" ({row['hessian']})" if "hessian" in row else "")


def solver_cells(row, targets):
    """The last six cells of a row: solve-time median and p99 against the targets, max,
    iterations, failed solves, build time ('-' for controllers without a solver)."""
    t, it = row.get("solve_time_ms"), row.get("iterations")
    if not t:
        return "- | - | - | - | - | - |"
    return (f"{t['median']:.2f}{' (met)' if t['median'] < targets['median_ms'] else ' (MISSED)'} | "
            f"{t['p99']:.2f}{' (met)' if t['p99'] < targets['p99_ms'] else ' (MISSED)'} | {t['max']:.1f} | "
            f"{it['median']:g}/{it['max']} | {row['failed_solves']} | {row['build_time_s']:.1f} |")


def write_results(out_dir, name, env, problem, cfg, targets, rows):
    """Write <out_dir>/<name>.json; returns the path without suffix (for the .md)."""
    out = Path(out_dir) / name
    out.parent.mkdir(parents=True, exist_ok=True)
    write_json(out.with_suffix(".json"), {"environment": env, "problem": problem,
                                          "duration_s": cfg.closed_loop.duration_s,
                                          "closed_loop": cfg.closed_loop.model_dump(mode="json"),
                                          "targets": targets, "cases": rows})
    return out
