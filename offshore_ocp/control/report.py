"""What every ``ocp simulate`` device reports the same way: the MPC's per-step solve
figures, the solve-time table and the summary's first and last lines."""
import numpy as np


def time_statistics(times_s):
    """Median, 99th percentile, maximum and mean of per-step times, in ms."""
    t = np.asarray(times_s) * 1e3
    return {"median": float(np.median(t)), "p99": float(np.percentile(t, 99)), "max": float(t.max()),
            "mean": float(t.mean())}


def solver_summary(ctrl):
    """Per-step solve and prediction times, iterations, failures and options of an MpcController's run;
    for the real-time iteration the preparation and feedback phases apart (the feedback is
    the latency from the measurement to the command)."""
    h = ctrl.horizon
    its = np.asarray(h.iterations)
    out = {"solve_time_ms": time_statistics(h.solve_times),
           "prediction_time_ms": time_statistics(ctrl.prediction_times),
           "iterations": {"median": float(np.median(its)), "max": int(its.max())},
           "failed_solves": int(ctrl.failures), "fallbacks_to_last_plan": int(ctrl.fallbacks),
           "budget_cuts": int(h.budget_cuts),
           "largest_limiter_correction": float(ctrl.largest_clamp),
           "hessian": h.hessian, "solver_options": h.options}       # write_json makes it JSON (results._plain)
    if hasattr(h, "feedback_times"):
        out["preparation_time_ms"] = time_statistics(h.preparation_times)
        out["feedback_time_ms"] = time_statistics(h.feedback_times)
        out["qp_solver"] = h.qp_solver
        out["compiled"] = bool(getattr(h, "compiled", False))
    elif h.solver_name == "sqp":
        out["qp_solver"] = h.options["qpsol"]
    return out


def step_table(ctrl, period):
    """The MPC's figures per step (``solve_times.csv``): time, solve time, iterations (the
    QP's for sqp-rti), success and budget cut as 1/0, and for sqp-rti the two phases."""
    h = ctrl.horizon
    n = len(h.solve_times)
    table = {"t_s": np.arange(n) * period, "solve_time_s": np.asarray(h.solve_times),
             "iterations": np.asarray(h.iterations, dtype=float),
             "success": np.asarray(ctrl.step_success, dtype=float),
             "budget_cut": np.asarray(ctrl.step_budget_cut, dtype=float)}
    if hasattr(h, "feedback_times"):
        table["preparation_s"] = np.asarray(h.preparation_times)
        table["feedback_s"] = np.asarray(h.feedback_times)
    return table


def controller_line(s):
    return f"controller {s['controller']}" + (f" ({s['solver']}, {s['predictor']} predictor)"
                                               if s["controller"] == "mpc" else "")


def solve_time_lines(s):
    if "solve_time_ms" not in s:
        return []
    t = s["solve_time_ms"]
    lines = [f"solve time per step: median {t['median']:.2f} ms, p99 {t['p99']:.2f} ms, "
             f"max {t['max']:.1f} ms; {s['failed_solves']} failed solves"]
    if "prediction_time_ms" in s:
        p = s["prediction_time_ms"]
        lines.append(f"prediction per step: median {p['median']:.3f} ms, p99 {p['p99']:.3f} ms")
    if "feedback_time_ms" in s:
        f, p = s["feedback_time_ms"], s["preparation_time_ms"]
        lines.append(f"feedback phase: median {f['median']:.3f} ms, p99 {f['p99']:.3f} ms, max {f['max']:.2f} ms; "
                     f"preparation median {p['median']:.3f} ms ({s['qp_solver']}"
                     f"{', compiled' if s['compiled'] else ''})")
    if s.get("budget_cuts"):
        lines.append(f"the step budget cut in {s['budget_cuts']} times")
    return lines
