"""What every ``ocp simulate`` device reports the same way: the MPC's per-step solve
figures, the solve-time table and the summary's first and last lines."""
import numpy as np


def solver_summary(ctrl):
    """Per-step solve times, iterations, failures and options of an MpcController's run."""
    h = ctrl.horizon
    times = np.asarray(h.solve_times) * 1e3
    its = np.asarray(h.iterations)
    return {"solve_time_ms": {"median": float(np.median(times)), "p99": float(np.percentile(times, 99)),
                              "max": float(times.max()), "mean": float(times.mean())},
            "iterations": {"median": float(np.median(its)), "max": int(its.max())},
            "failed_solves": int(ctrl.failures), "fallbacks_to_last_plan": int(ctrl.fallbacks),
            "largest_limiter_correction": float(ctrl.largest_clamp),
            "hessian": h.hessian, "solver_options": h.options}       # write_json makes it JSON (results._plain)


def solve_time_table(result, period):
    n = result.solve_times_s.size
    return {"t_s": np.arange(n) * period, "solve_time_s": result.solve_times_s}


def controller_line(s):
    return f"controller {s['controller']}" + (f" ({s['solver']}, {s['predictor']} predictor)"
                                               if s["controller"] == "mpc" else "")


def solve_time_lines(s):
    if "solve_time_ms" not in s:
        return []
    t = s["solve_time_ms"]
    return [f"solve time per step: median {t['median']:.2f} ms, p99 {t['p99']:.2f} ms, "
            f"max {t['max']:.1f} ms; {s['failed_solves']} failed solves"]
