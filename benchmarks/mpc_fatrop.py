"""Benchmark: why the fatrop MPC of the A-frame heave compensation needs about ten
interior-point iterations per 10 Hz step, and whether fatrop's own options cut them.

    python -m benchmarks.mpc_fatrop [--quick] [--out-dir DIR]

The closed loop of benchmarks/mpc_aframe.py (problems/aframe_mpc.yaml, autoregressive
predictor) over 60 s (``--quick``: 30 s and four variants), once per set of fatrop options
(the default and the real-time use once more over 10 minutes, not with ``--quick``):
the controller is built as ``ocp simulate`` builds it and its solver replaced by one made
with the variant's options. The problems the run with the default options solved are then
solved again offline: repeated on the same data from their own solution (what restarting
the barrier costs), from the shifted warm start without the bounds (what the nonlinearity
costs), and by IPOPT given the full primal-dual warm start (what passing z and mu on would
give); and the iterations are set against the bounds whose activity changed.
Writes <out-dir>/mpc_fatrop.{md,json} (``--quick``: mpc_fatrop_quick.*).
"""
import contextlib
import io
import sys
import time
from pathlib import Path

import casadi as ca
import numpy as np

from offshore_ocp.devices.aframe import simulate as S
from offshore_ocp.io.config import load_config
from offshore_ocp.io.results import write_json

from .harness import arguments, environment, header_lines, load_average

ROOT = Path(__file__).resolve().parent.parent
PROBLEM = ROOT / "problems/aframe_mpc.yaml"
PUSH = {"bound_push": 1e-8, "bound_frac": 1e-8}
# fatrop 1.x has no warm_start_init_point; bound_push/bound_frac are what is left of it
# (how far the slacks of a warm start are moved off their bounds).
# (name, fatrop options over the default ones, report a max_iter exit as converged so its iterate is applied)
VARIANTS = [
    ("today", {}, False),
    ("mu_init 1e-1 (fatrop's default)", {"mu_init": 1e-1}, False),
    ("mu_init 1e-5", {"mu_init": 1e-5}, False),
    ("mu_init 1e-7", {"mu_init": 1e-7}, False),
    ("mu_init 1e-9", {"mu_init": 1e-9}, False),
    ("mu_init 1e-5, bound_push/frac 1e-8", {"mu_init": 1e-5, **PUSH}, False),
    ("mu_init 1e-7, bound_push/frac 1e-8", {"mu_init": 1e-7, **PUSH}, False),
    ("mu_init 1e-9, bound_push/frac 1e-8", {"mu_init": 1e-9, **PUSH}, False),
    ("tol 1e-3", {"tol": 1e-3}, False),
    ("tol 1e-4", {"tol": 1e-4}, False),
    ("tol 1e-5", {"tol": 1e-5}, False),
    ("tol 1e-8", {"tol": 1e-8}, False),
    ("faster barrier decrease", {"mu_linear_decrease_factor": 0.01, "mu_superlinear_decrease_power": 2.0}, False),
    ("max_iter 1, iterate applied", {"max_iter": 1}, True),
    ("max_iter 2, iterate applied", {"max_iter": 2}, True),
    ("max_iter 1, controller's fallback", {"max_iter": 1}, False),
    ("max_iter 2, controller's fallback", {"max_iter": 2}, False),
]
QUICK = ("today", "mu_init 1e-7, bound_push/frac 1e-8", "tol 1e-4", "max_iter 1, iterate applied")
LONG = ("today", "max_iter 1, iterate applied")     # run again over 10 minutes: does the real-time use stay stable
DURATION_S, QUICK_DURATION_S, LONG_DURATION_S = 60.0, 30.0, 600.0    # settle_s is 20 s
# Names tried on the fatrop CasADi ships: IPOPT's warm-start options, fatrop 0.x's and the
# 1.x ones the variants use; only whether a name is taken is checked, so the values are
# just of the right type (defaults where known).
PROBE = {"warm_start_init_point": True, "warm_start_bound_push": 1e-9, "warm_start_mult_bound_push": 1e-9,
         "warm_start_slack_bound_push": 1e-9, "mu_strategy": "adaptive", "kappa_eta": 10.0,
         "accept_every_trial_step": False, "iterative_refinement": True, "max_watchdog_steps": 4, "smax": 100.0,
         "kappa_sigma": 1e10, "bound_relax_factor": 1e-8, "mu_init": 1e-3, "tol": 1e-6, "tolerance": 1e-6,
         "bound_push": 1e-2, "bound_frac": 1e-2, "tol_acceptable": 1e-6, "acceptable_iter": 15,
         "barrier_tol_factor": 10.0, "mu_linear_decrease_factor": 0.2, "mu_superlinear_decrease_power": 1.5,
         "mu_allow_fast_monotone_decrease": True, "compl_inf_tol": 1e-4, "constr_viol_tol": 1e-4, "tau_min": 0.99,
         "lam_max": 1e3, "linsol_lu_fact_tol": 1e-5, "linsol_it_ref": True, "watchdog_trial_iter_max": 3}
# IPOPT on the same NLP with the exact Hessian (as fatrop) and everything a barrier warm start needs.
IPOPT_WARM = {"print_level": 0, "sb": "yes", "warm_start_init_point": "yes", "mu_strategy": "monotone",
              "mu_init": 1e-8, "warm_start_bound_push": 1e-9, "warm_start_mult_bound_push": 1e-9,
              "warm_start_slack_bound_push": 1e-9}
REPEAT_EVERY = 5        # every 5th problem for the offline re-solves: 120 of the 600
LOG_STEP = 120          # the step whose iteration log is written out


class SwappedSolver:
    """Stands in for ``RecedingHorizon.solver``: calls a fatrop solver built with other
    options, keeps every call if asked (the problems the offline analyses solve again),
    and, for the real-time use, reports a max_iter exit with a finite iterate as converged
    so that the controller applies that iterate instead of its last converged plan."""

    def __init__(self, solver, record=False, accept_iterate=False):
        self.solver, self.accept_iterate = solver, accept_iterate
        self.calls = [] if record else None
        self.timing, self.max_iter_exits, self._finite = [], 0, True

    def __call__(self, **kw):
        sol = self.solver(**kw)
        st = self.solver.stats()
        self._finite = bool(np.all(np.isfinite(np.asarray(sol["x"]))))
        self.max_iter_exits += int(st.get("fatrop", {}).get("return_flag") == 1)     # fatrop's MaxIterExceeded
        self.timing.append(dict(st.get("fatrop", {})))
        if self.calls is not None:
            self.calls.append(({k: np.array(v) for k, v in kw.items()}, {k: np.array(v) for k, v in sol.items()}))
        return sol

    def stats(self):
        st = dict(self.solver.stats())
        if self.accept_iterate and self._finite:
            st["success"] = True
        return st


def closed_loop_config(duration_s):
    cfg = load_config(PROBLEM)
    return cfg.model_copy(update={"closed_loop": cfg.closed_loop.model_copy(update={"duration_s": duration_s})})


def with_fatrop(options, over):
    return {**options, "fatrop": {**options["fatrop"], **over}}


def percentile_row(values):
    v = np.asarray(values, dtype=float)
    return {"median": float(np.median(v)), "mean": float(v.mean()), "p99": float(np.percentile(v, 99)),
            "max": float(v.max())}


def time_split(timing):
    """Per solve: fatrop's total, its own linear algebra and the Hessian evaluation (ms),
    medians over the run (why an iteration costs what it costs)."""
    get = lambda key: np.median([1e3 * t.get(key, np.nan) for t in timing])
    its = np.array([max(t.get("iterations_count", 1), 1) for t in timing])
    totals = np.array([1e3 * t.get("time_total", np.nan) for t in timing])
    return {"fatrop_total_ms": get("time_total"), "search_direction_ms": get("compute_sd_time"),
            "hessian_eval_ms": get("eval_hess_time"), "jacobian_eval_ms": get("eval_jac_time"),
            "per_iteration_ms": float(np.median(totals / its))}


def run_variant(cfg, sc, mru, over, accept_iterate, record=False):
    """One closed loop with the default fatrop options updated by ``over``."""
    ctrl = S.mpc_controller(cfg, sc, mru, "fatrop")
    h = ctrl.horizon
    options = with_fatrop(h.options, over)
    swap = h.solver = SwappedSolver(ca.nlpsol("mpc", "fatrop", h.nlp, options), record, accept_iterate)
    result = S.run(sc, ctrl, mru)
    its = np.asarray(h.iterations)
    m = result.metrics
    row = {"fatrop_options": options["fatrop"], "efficiency": m["efficiency"],
           "load_heave_std_m": m["load_heave_std_m"], "load_heave_max_m": m["load_heave_max_m"],
           "peak_rope_speed_m_s": m["peak_rope_speed_m_s"],
           "peak_rope_acceleration_m_s2": m["peak_rope_acceleration_m_s2"], "limits_violated": m["limits_violated"],
           "iterations": {"first_solve": int(its[0]), **percentile_row(its[1:])},
           "solve_time_ms": percentile_row(1e3 * np.asarray(h.solve_times)),
           "failed_solves": int(ctrl.failures), "fallbacks_to_last_plan": int(ctrl.fallbacks),
           "max_iter_exits": swap.max_iter_exits, "time_split": time_split(swap.timing),
           "wall_time_s": result.stats["wall_time_s"]}
    return row, swap.calls, h


def reference_row(cfg, mru):
    """``ocp simulate``'s own path with the default options, to check that swapping the solver
    reproduces it."""
    _, s = S.simulate(cfg, "mpc", "fatrop", mru=mru)
    return {"efficiency": s["efficiency"], "iterations": s["iterations"], "solve_time_ms": s["solve_time_ms"]}


def solve_as(solver, kw, sol, start, bounds=True):
    """Solve one recorded problem: from its shifted warm start as in the loop, or from its
    own solution (x and multipliers) with the data unchanged; bounds dropped if asked."""
    if start == "exact":
        kw = {**kw, "x0": sol["x"], "lam_x0": sol["lam_x"], "lam_g0": sol["lam_g"]}
    if not bounds:
        kw = {**kw, "lbx": -np.inf, "ubx": np.inf}
    solver(**kw)
    return int(solver.stats()["iter_count"])


def replay(solver, calls, start, bounds=True):
    picked = calls[1::REPEAT_EVERY]        # the first call is the cold start
    its = [solve_as(solver, kw, sol, start, bounds) for kw, sol in picked]
    return {"solves": len(its), **percentile_row(its)}


def probe_options(nlp, options, call):
    """Which option names the fatrop CasADi ships takes: CasADi asks fatrop each name's
    type at the first solve and raises 'Fatrop option not supported' for an unknown one."""
    kw, _ = call
    out = {}
    for name, value in PROBE.items():
        try:
            ca.nlpsol("probe", "fatrop", nlp, with_fatrop(options, {name: value}))(**kw)
            out[name] = "exists"
        except RuntimeError as e:
            msg = str(e)
            out[name] = "not in this fatrop" if "option not supported" in msg else msg.strip().splitlines()[-1]
    return out


def iteration_rows(text):
    """fatrop's iteration table (print_level 5): iter, inf_pr, inf_du, log10(mu), alpha_du, alpha_pr."""
    rows = []
    for line in text.splitlines():
        tok = line.split()
        if len(tok) == 10 and tok[0].isdigit():
            rows.append({"iter": int(tok[0]), "inf_pr": float(tok[2]), "inf_du": float(tok[3]),
                         "lg_mu": float(tok[4]), "alpha_du": float(tok[7]), "alpha_pr": float(tok[8].rstrip("fhxw"))})
    return rows


def logging_solver(nlp, options):
    return ca.nlpsol("log", "fatrop", nlp, with_fatrop(options, {"print_level": 5}))


def logged_solve(solver, kw, sol, start):
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):      # CasADi writes fatrop's output to sys.stdout
        solve_as(solver, kw, sol, start)
    return iteration_rows(buf.getvalue())


def barrier_levels(nlp, options, calls, start="shift"):
    """Mean number of iterations spent at each barrier parameter over the sampled
    problems; row i of fatrop's table shows the mu step i was taken with."""
    counts, n = {}, 0
    solver = logging_solver(nlp, options)
    for kw, sol in calls[1::REPEAT_EVERY]:
        for r in logged_solve(solver, kw, sol, start)[1:]:
            counts[r["lg_mu"]] = counts.get(r["lg_mu"], 0) + 1
        n += 1
    return {f"{lg:g}": c / n for lg, c in sorted(counts.items(), reverse=True)}


def activity_changes(calls, iterations, tol=1e-5):
    """Iterations of each warm step against the number of bounds whose activity differs
    between the shifted warm start and the solution (the active-set change the interior
    point has to make)."""
    lb, ub = (np.asarray(calls[0][0][k], dtype=float).ravel() for k in ("lbx", "ubx"))
    active = lambda w: (w - lb < tol) | (ub - w < tol)
    changes = np.array([int(np.sum(active(np.asarray(kw["x0"]).ravel()) != active(np.asarray(sol["x"]).ravel())))
                        for kw, sol in calls[1:]])
    its = np.asarray(iterations[1:])
    buckets = [(0, 0), (1, 1), (2, 2), (3, 3), (4, 4), (5, 6), (7, 99)]
    table = [{"changes": f"{lo}" if lo == hi else (f"{lo}-{hi}" if hi < 99 else f">={lo}"),
              "steps": int(np.sum((changes >= lo) & (changes <= hi))),
              "iterations_median": float(np.median(its[(changes >= lo) & (changes <= hi)]))}
             for lo, hi in buckets if np.any((changes >= lo) & (changes <= hi))]
    return {"bounded_variables": int(np.isfinite(lb).sum()), "correlation": float(np.corrcoef(changes, its)[0, 1]),
            "table": table}


def offline(h, calls, iterations, best_over):
    """The analyses on the problems of the default run (module docstring)."""
    nlp, today = h.nlp, h.options
    fatrop = lambda over: ca.nlpsol("r", "fatrop", nlp, with_fatrop(today, over))
    ipopt = ca.nlpsol("r", "ipopt", nlp, {"expand": True, "print_time": False,
                                          "ipopt": {**IPOPT_WARM, "tol": today["fatrop"]["tol"]}})
    kw, sol = calls[LOG_STEP]
    log_today, log_best = logging_solver(nlp, today), logging_solver(nlp, with_fatrop(today, best_over))
    unbounded = {**kw, "lbx": -np.inf, "ubx": np.inf}
    return {
        "replays": {
            "fatrop today, shifted start (as in the loop)": replay(fatrop({}), calls, "shift"),
            "fatrop today, shifted start, no bounds": replay(fatrop({}), calls, "shift", bounds=False),
            "fatrop today, own solution, same data": replay(fatrop({}), calls, "exact"),
            "ipopt full warm start, shifted start": replay(ipopt, calls, "shift"),
            "ipopt full warm start, own solution, same data": replay(ipopt, calls, "exact")},
        "barrier_levels": {"today, shifted start": barrier_levels(nlp, today, calls),
                           "today, own solution": barrier_levels(nlp, today, calls, "exact"),
                           "mu_init 1e-7, bound_push/frac 1e-8, shifted start":
                               barrier_levels(nlp, with_fatrop(today, {"mu_init": 1e-7, **PUSH}), calls)},
        "activity": activity_changes(calls, iterations),
        "iteration_log": {"step": LOG_STEP,
                          "today, shifted start": logged_solve(log_today, kw, sol, "shift"),
                          "today, own solution": logged_solve(log_today, kw, sol, "exact"),
                          # a solver of its own: CasADi rebuilds fatrop when the bounds' structure changes
                          # and the rebuilt one runs on fatrop's default options
                          "today, shifted start, no bounds": logged_solve(logging_solver(nlp, today), unbounded, sol,
                                                                          "shift"),
                          "recommended, shifted start": logged_solve(log_best, kw, sol, "shift")},
        "ipopt_options": IPOPT_WARM,
    }


def repeat_iterations(h, calls, over):
    """A variant's solve repeated on the same data from the exact previous solution."""
    return replay(ca.nlpsol("r", "fatrop", h.nlp, with_fatrop(h.options, over)), calls, "exact")


def recommend(rows):
    """Today's options unless another variant keeps the efficiency within 0.2 points and
    the limits, and needs fewer iterations (mean over the warm steps) and less time; only
    variants the controller runs unchanged and whose solves all converge (a max_iter exit
    is a failed solve to the controller; applying it needs a code change)."""
    today = rows[0]
    ok = [r for r in rows[1:] if not r["accept_iterate"] and r["failed_solves"] == 0
          and r["efficiency"] >= today["efficiency"] - 0.002
          and not r["limits_violated"]
          and r["iterations"]["mean"] < today["iterations"]["mean"]
          and r["solve_time_ms"]["median"] < today["solve_time_ms"]["median"]]
    return min(ok, key=lambda r: r["iterations"]["mean"]) if ok else today


def fatrop_version():
    found = sorted(Path(ca.__file__).parent.glob("libfatrop.so.*"))
    return found[-1].name.removeprefix("libfatrop.so.") if found else "unknown"


def variant_line(r, today):
    it, t = r["iterations"], r["solve_time_ms"]
    rep = r.get("repeat")
    return (f"| {r['name']} | {100 * r['efficiency']:.2f} % | {100 * (r['efficiency'] - today['efficiency']):+.2f} | "
            f"{it['median']:g} / {it['mean']:.1f} / {it['max']:g} / {it['first_solve']} | "
            + (f"{rep['median']:g} / {rep['max']:g} | " if rep else "- | ")
            + f"{t['median']:.1f} / {t['p99']:.1f} / {t['max']:.0f} | {r['time_split']['per_iteration_ms']:.2f} | "
            f"{r['max_iter_exits']} | {r['failed_solves']}/{r['fallbacks_to_last_plan']} | "
            f"{100 * r['load_heave_max_m']:.1f} | {r['peak_rope_acceleration_m_s2']:.2f} | "
            f"{'VIOLATED' if r['limits_violated'] else 'kept'} |")


def variants_table(rows):
    lines = ["| variant | efficiency | vs today [points] | iterations median / mean / max (warm steps) / first solve | "
             "repeat on same data: iterations median / max | solve [ms] median / p99 / max | ms per iteration | "
             "max_iter exits | failed solves / fallbacks | load heave max [cm] | peak rope acc. [m/s^2] | limits |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    return lines + [variant_line(r, rows[0]) for r in rows]


def offline_lines(off):
    lines = ["| replay (every 5th problem of the default run) | solves | iterations median | mean | max |",
             "|---|---|---|---|---|"]
    lines += [f"| {k} | {v['solves']} | {v['median']:g} | {v['mean']:.1f} | {v['max']:g} |"
              for k, v in off["replays"].items()]
    lines += ["", "Mean iterations per solve at each barrier parameter (log10 mu):", ""]
    lines += [f"- {k}: " + ", ".join(f"{lg}: {n:.2f}" for lg, n in v.items()) + f" (total {sum(v.values()):.2f})"
              for k, v in off["barrier_levels"].items()]
    a = off["activity"]
    lines += ["", f"Iterations against the bounds whose activity changed between the shifted warm start and the "
              f"solution ({a['bounded_variables']} bounded variables, correlation {a['correlation']:.2f}):", "",
              "| bounds changed | steps | iterations median |", "|---|---|---|"]
    lines += [f"| {t['changes']} | {t['steps']} | {t['iterations_median']:g} |" for t in a["table"]]
    return lines


def log_lines(log):
    lines = [f"Iteration logs of step {log['step']} (iter: inf_pr, inf_du, log10 mu, alpha_du, alpha_pr):", ""]
    for k, rows in log.items():
        if k != "step":
            lines.append(f"- {k}: " + "; ".join(f"{r['iter']}: {r['inf_pr']:.1e}, {r['inf_du']:.1e}, {r['lg_mu']:g}, "
                                                 f"{r['alpha_du']:.2f}, {r['alpha_pr']:.2f}" for r in rows))
    return lines


def intro_lines(cfg, today, reference):
    c = cfg.closed_loop
    return [
        f"Closed loop of problems/aframe_mpc.yaml (autoregressive predictor, horizon {c.mpc.horizon_s:g} s, "
        f"{c.mpc.steps_per_interval} RK4 steps per interval), MPC solver fatrop on the exact Hessian; each variant "
        f"replaces the controller's solver by one with the default options {today['fatrop_options']} updated as named. "
        f"Iterations and solve times are per 10 Hz step, the cold first solve apart; efficiency over t >= "
        f"{c.settle_s:g} s. `ocp simulate`'s own path with the default options gave efficiency "
        f"{100 * reference['efficiency']:.2f} %, iterations median {reference['iterations']['median']:g}, "
        f"solve median {reference['solve_time_ms']['median']:.1f} ms (the swapped-solver run: "
        f"{100 * today['efficiency']:.2f} %, {today['iterations']['median']:g})."]


def rti_lines(rows, long_rows):
    today = rows[0]
    lines = []
    rti = [r for r in rows if r["accept_iterate"] and not r["limits_violated"]]
    if rti:
        r = max(rti, key=lambda r: r["efficiency"])
        lines += [f"Real-time use (needs the controller to apply a max_iter exit): best {r['name']}, efficiency "
                  f"{100 * r['efficiency']:.2f} % ({100 * (r['efficiency'] - today['efficiency']):+.2f} points), "
                  f"solve median {r['solve_time_ms']['median']:.1f} ms, p99 {r['solve_time_ms']['p99']:.1f} ms.", ""]
    if any(not r["accept_iterate"] and r["failed_solves"] and not r["fallbacks_to_last_plan"] for r in rows):
        lines += ["With the controller's own handling every max_iter exit is a failed solve, but as none ever "
                  "converged there is no plan to fall back on and the controller applies the iterate all the same: "
                  "the same loop as 'iterate applied', by accident of the fallback rule (one converged solve would "
                  "make the failures after it follow that plan for up to the horizon).", ""]
    if long_rows:
        lines += [f"Over {LONG_DURATION_S:g} s:", "", "| variant | efficiency | iterations median / max | "
                  "solve [ms] median / p99 / max | load heave max [cm] | limits |", "|---|---|---|---|---|---|"]
        lines += [f"| {r['name']} | {100 * r['efficiency']:.2f} % | {r['iterations']['median']:g} / "
                  f"{r['iterations']['max']:g} | {r['solve_time_ms']['median']:.1f} / "
                  f"{r['solve_time_ms']['p99']:.1f} / {r['solve_time_ms']['max']:.0f} | "
                  f"{100 * r['load_heave_max_m']:.1f} | "
                  f"{'VIOLATED' if r['limits_violated'] else 'kept'} |" for r in long_rows] + [""]
    return lines


def finding_lines(rows, best, long_rows):
    today = rows[0]
    t = today["time_split"]
    lines = [f"Per solve with the default options (medians): fatrop {t['fatrop_total_ms']:.1f} ms, of which the "
             f"Hessian evaluations {t['hessian_eval_ms']:.1f} ms, the Jacobians {t['jacobian_eval_ms']:.1f} ms and "
             f"fatrop's search directions {t['search_direction_ms']:.1f} ms; {t['per_iteration_ms']:.2f} ms per "
             "iteration.", ""]
    lines += [f"- {r['name']}: {r['iterations']['max']:g} iterations per step" for r in rows
              if "max_iter" in r["over"]]
    lines += ["(fatrop 1.x checks max_iter after counting the next iteration: max_iter k stops after k + 1 "
              "iterations, k >= 1.)" if any("max_iter" in r["over"] for r in rows) else "", ""]
    lines += rti_lines(rows, long_rows)
    lines.append(
        f"Recommended (controller unchanged): **{best['name']}** ({best['fatrop_options']}): efficiency "
        f"{100 * best['efficiency']:.2f} % ({100 * (best['efficiency'] - today['efficiency']):+.2f} points), "
        f"iterations mean {best['iterations']['mean']:.1f} (today {today['iterations']['mean']:.1f}), solve median "
        f"{best['solve_time_ms']['median']:.1f} ms (today {today['solve_time_ms']['median']:.1f})."
        + (" No variant cut the iterations with the efficiency within 0.2 points." if best is today else ""))
    return lines


def markdown(env, total, cfg, version, probe, reference, rows, off, best, long_rows):
    c = cfg.closed_loop
    return ([f"# fatrop in the A-frame heave-compensation MPC: iterations per step ({c.duration_s:g} s, "
             f"{1 / c.period_s:g} Hz)", ""] + header_lines(env, total)
            + [f"- fatrop {version} (the library CasADi {ca.__version__} ships)", ""]
            + intro_lines(cfg, rows[0], reference)
            + ["", "## Options", "", "| option | in this fatrop |", "|---|---|"]
            + [f"| {k} | {v} |" for k, v in probe.items()]
            + ["", "## Closed loop per variant", ""] + variants_table(rows)
            + ["", "'iterate applied': a solve stopped by max_iter is taken as converged, so its iterate drives the "
               "drum (real-time use); 'controller's fallback': the controller treats it as failed and follows its "
               "last converged plan. 'repeat on same data': the problems of the default run solved again from their "
               "own solution.", "", *finding_lines(rows, best, long_rows), "",
               "## Where the iterations go (problems of the default run, solved offline)", ""]
            + offline_lines(off) + ["", *log_lines(off["iteration_log"])])


def variant_rows(cfg, names):
    """The closed loop per variant; the first one's calls are kept for the offline analyses."""
    sc = S.scenario(cfg)
    mru = S.mru_record(cfg, sc)
    rows, kept = [], None
    for name, over, accept in VARIANTS:
        if name not in names:
            continue
        row, rec, horizon = run_variant(cfg, sc, mru, over, accept, record=not rows)
        kept = kept or (rec, horizon)
        rows.append({"name": name, "over": over, "accept_iterate": accept, **row})
        print(f"{cfg.closed_loop.duration_s:g} s, {name}: efficiency {100 * row['efficiency']:.2f} %, iterations "
              f"median {row['iterations']['median']:g}, solve median {row['solve_time_ms']['median']:.1f} ms",
              file=sys.stderr, flush=True)
    return rows, kept, mru


def main():
    args, command = arguments("mpc_fatrop.py", __doc__, f"{QUICK_DURATION_S:g} s and four variants, no 10-minute runs")
    cfg = closed_loop_config(QUICK_DURATION_S if args.quick else DURATION_S)
    load0, start = load_average(), time.perf_counter()
    rows, (calls, h), mru = variant_rows(cfg, QUICK if args.quick else [v[0] for v in VARIANTS])
    for r in rows:
        if r["over"].get("max_iter") is None:
            r["repeat"] = repeat_iterations(h, calls, r["over"])
    reference = reference_row(cfg, mru)
    probe = probe_options(h.nlp, h.options, calls[1])
    best = recommend(rows)
    off = offline(h, calls, h.iterations, best["over"])
    long_rows = [] if args.quick else variant_rows(closed_loop_config(LONG_DURATION_S), LONG)[0]
    total = time.perf_counter() - start
    env = environment(command, load0, load_average())
    version = fatrop_version()
    out = Path(args.out_dir) / ("mpc_fatrop" + ("_quick" if args.quick else ""))
    out.parent.mkdir(parents=True, exist_ok=True)
    write_json(out.with_suffix(".json"), {
        "environment": env, "fatrop": version, "problem": str(PROBLEM.relative_to(ROOT)),
        "duration_s": cfg.closed_loop.duration_s, "option_probe": probe, "reference_ocp_simulate": reference,
        "variants": rows, "offline": off, "recommended": best["name"], "long_runs": long_rows,
        "long_duration_s": LONG_DURATION_S})
    out.with_suffix(".md").write_text("\n".join(markdown(env, total, cfg, version, probe, reference, rows, off,
                                                         best, long_rows)) + "\n")
    print(f"wrote {out}.md/.json ({total:.0f} s)", file=sys.stderr)


if __name__ == "__main__":
    main()
