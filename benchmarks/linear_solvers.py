"""Benchmark: IPOPT's linear solvers (MUMPS, SPRAL) and fatrop on the long offline OCPs.

    python -m benchmarks.linear_solvers [--quick] [--out-dir DIR] [--repeats R] [--fatrop-6000]
    python -m benchmarks.linear_solvers --render benchmarks/results/linear_solvers.json   # its .md again

The A-frame in a sea state (problems/aframe_heave.yaml with vessel.sea_state Hs 2.5 m,
Tp 9 s, seed 1) over 60, 120, 300 and 600 s: 600, 1200, 3000 and 6000 intervals of 0.1 s.
Every horizon runs in a fresh process (so the peak memory is its own) that builds the
problem once:
1. IPOPT: multiple shooting (``MultipleShooting``, its own gradient, Jacobian and exact
   Hessian), tol 1e-8, once with each linear-solver variant in turn, R rounds (the order
   reversed every other round, so the variants are paired A B .. B A), medians of: the
   solve, the function evaluations (the sum of the ``t_wall_nlp_*`` stats), the rest
   (IPOPT's own work) and of that the linear solver's (IPOPT's timer
   StdAugSystemSolverMultiSolve: ordering, scaling, factorizations and back solves; from
   ``print_timing_statistics``). For comparison one variant that is no solver option: the
   problem with its path rows divided by their Bound's scale (``scale_path_rows``). MUMPS
   and SPRAL once more at 3000 intervals in a process started with OMP_CANCELLATION=TRUE
   and OMP_PROC_BIND=TRUE.
2. fatrop: the same OCP written stage by stage (:func:`stage_nlp`: w = x_0, u_0, x_1, ...,
   x_N, constraints in the same order, ``structure_detection`` auto, ``expand``), solved
   by fatrop and, R rounds paired with it, by multiple shooting + IPOPT + MUMPS (on its
   default threads, and on one as fatrop's evaluations are); and once
   by IPOPT on the very same stage-ordered NLP (not expanded) as the check that it is the
   same problem (its objective against multiple shooting's). At 600 intervals also: IPOPT
   and fatrop on the NLP with the rope-tension rows not scaled, and fatrop, IPOPT on the
   stage-ordered NLP and multiple shooting at tol 1e-12 (where the objectives must agree
   to far better than 1e-6: at tol 1e-8 they differ by the tolerance). 6000 intervals only
   with ``--fatrop-6000`` (the build is extrapolated otherwise).
Each figure comes with the 1-minute load average while it was measured (the machine is
shared). A case that fails is recorded, not fatal.
Writes <out-dir>/linear_solvers.{md,json} (``--quick``: 600 and 1200 intervals, MUMPS and
SPRAL, fatrop at 600, 2 rounds; linear_solvers_quick.*).
"""
import json
import os
import re
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

from .harness import FreshRunError, arguments, environment, fresh_run, header_lines, load_average

ROOT = Path(__file__).resolve().parent.parent
SEA = {"sea_state": {"hs": 2.5, "tp": 9.0, "seed": 1}}
HORIZONS = (60.0, 120.0, 300.0, 600.0)
TOL = 1e-8
SPRAL_ENV = {"OMP_CANCELLATION": "TRUE", "OMP_PROC_BIND": "TRUE"}
SCALED = "mumps, path rows / Bound.scale"
# (name, IPOPT options over MultipleShooting's defaults)
VARIANTS = [
    ("mumps", {"ipopt.linear_solver": "mumps"}),
    ("spral", {"ipopt.linear_solver": "spral"}),
    ("spral, metis order, no scaling", {"ipopt.linear_solver": "spral", "ipopt.spral_order": "metis",
                                        "ipopt.spral_scaling": "none"}),
    ("mumps, AMD order", {"ipopt.linear_solver": "mumps", "ipopt.mumps_pivot_order": 0}),
    ("mumps, no permuting/scaling", {"ipopt.linear_solver": "mumps", "ipopt.mumps_permuting_scaling": 0,
                                     "ipopt.mumps_scaling": 0}),
    ("mumps, pivtol 1e-8", {"ipopt.linear_solver": "mumps", "ipopt.mumps_pivtol": 1e-8}),
    # not a solver option: the problem with its path rows divided by their Bound's scale
    (SCALED, {"ipopt.linear_solver": "mumps"}),
]
QUICK_VARIANTS = ("mumps", "spral")
FATROP = {"print_level": 0, "tol": TOL, "max_iter": 1000}
# IPOPT's timers (wall seconds) read from its output file after each solve
TIMERS = {"linear_solver_s": "StdAugSystemSolverMultiSolve", "search_direction_s": "ComputeSearchDirection",
          "symbolic_factorization_s": "LinearSystemSymbolicFactorization",
          "factorization_s": "LinearSystemFactorization", "back_solve_s": "LinearSystemBackSolve"}
WORKER_TIMEOUT_S = 7200


# ---- the problem ------------------------------------------------------------------------
def aframe_sea(horizon_s):
    """The A-frame's Ocp in the sea state over ``horizon_s`` (10 intervals per second)."""
    from offshore_ocp.devices import device_of
    from offshore_ocp.io.config import parse_config
    data = yaml.safe_load((ROOT / "problems/aframe_heave.yaml").read_text())
    data.update(horizon_s=float(horizon_s), vessel=SEA)
    cfg = parse_config(data, "problems/aframe_heave.yaml (sea state)")
    return device_of(cfg).problem.build(cfg, "ipopt")


def scale_path_rows(ocp):
    """``ocp`` with each path Bound (not the state and control bounds) divided by its
    scale, in place: the same optimum, better conditioned rows (the rope tension's, ~1e6 N,
    becomes ~1)."""
    from offshore_ocp.ocp.problem import Bound
    path = {id(b) for b in ocp.variable_bounds()[2]}
    ocp.bounds = [Bound(b.name, b.expr / b.scale, b.lower / b.scale, b.upper / b.scale, 1.0) if id(b) in path else b
                  for b in ocp.bounds]
    return ocp


def stage_nlp(ocp, z0, scaled=True):
    """The multiple-shooting NLP of ``ocp`` stage by stage, for fatrop's structure detection:
    w = [x_0, u_0, x_1, u_1, ..., x_N] with u_k the piecewise-constant controls of interval
    k, and constraints in the same order: x_0 = its fixed values, then per interval
    x_{k+1} - F(x_k, u_k) = 0 and the path bounds at its RK4 steps, the path bounds at the
    horizon's end last. F is ``ocp.interval_function()`` mapped over the intervals (one MX
    call node); the objective sum_k q_k + terminal(x_N); the state and control bounds as
    MultipleShooting takes them from the Ocp (``variable_bounds``). ``scaled``: each path
    row divided by its Bound's scale (the rope tension's: the load's weight), which leaves
    the optimum unchanged. ``z0``: MultipleShooting's start point, reordered.
    Returns (nlp, {x0, lbx, ubx, lbg, ubg, p}, equality flags)."""
    import casadi as ca

    from offshore_ocp.ocp import PiecewiseConstant
    from offshore_ocp.ocp.single_shooting import parameter_vector
    layout = ocp.decision_layout()
    if ocp.peaks or not all(isinstance(par, PiecewiseConstant) for _, par, _ in layout):
        raise ValueError("stage_nlp: piecewise-constant drives and no peak objectives only")
    nx, N, steps, n_p = ocp.model.nx, ocp.intervals, ocp.steps, len(ocp.p)
    nu = len(layout)
    F = ocp.interval_function()
    _, path_f, _, terminal, path = ocp.functions()
    t, x, u, p = ca.SX.sym("t"), ca.SX.sym("x", nx), ca.SX.sym("u", ocp.model.nu), ca.SX.sym("p", n_p)
    if ca.depends_on(ca.vertcat(path_f(t, x, u, p), terminal(t, x, u, p)), u):
        raise ValueError("stage_nlp: the terms at the horizon's end depend on the controls")
    fixed = [i for i in range(nx) if ocp.x.names[i] not in ocp.free_initial]
    if not fixed or ocp.model.complete_initial is not None:
        raise ValueError("stage_nlp: fixed initial states only")
    (xlo, xhi), (ulo, uhi), _ = ocp.variable_bounds()
    u_lo = np.array([ulo.get(name, -np.inf) for name, _, _ in layout])
    u_hi = np.array([uhi.get(name, np.inf) for name, _, _ in layout])
    scale = np.array([b.scale if scaled else 1.0 for b in path])
    lo, hi = np.array([b.lower for b in path]) / scale, np.array([b.upper for b in path]) / scale

    X = [ca.MX.sym(f"x{k}", nx) for k in range(N + 1)]
    U = [ca.MX.sym(f"u{k}", nu) for k in range(N)]
    P = ca.MX.sym("p", n_p * N)
    Pm = ca.reshape(P, n_p, N)
    xf, q, g = F.map(N)(ca.horzcat(*X[:-1]), ca.DM(ocp.grid[:-1]).T, ca.horzcat(*U), Pm)[:3]
    J = ca.sum2(q) + terminal(ocp.horizon, X[-1], ca.DM.zeros(ocp.model.nu), Pm[:, -1])
    x0 = np.asarray(ocp.x0, dtype=float)
    X0 = z0[: nx * (N + 1)].reshape((nx, N + 1), order="F")
    theta0 = z0[nx * (N + 1): nx * (N + 1) + ocp.n_decisions]
    theta = ca.MX.sym("theta", ocp.n_decisions)
    U0 = np.asarray(ca.Function("W", [theta], [ocp.interval_params(theta)])(theta0))     # nu x N
    row_scale = ca.repmat(ca.DM(scale), 1, steps)
    w, w0, lbw, ubw = [], [], [], []
    gs, lbg, ubg, equality = [], [], [], []

    def add(expr, lower, upper, eq):
        gs.append(expr)
        lbg.append(np.broadcast_to(lower, (expr.numel(),)))
        ubg.append(np.broadcast_to(upper, (expr.numel(),)))
        equality.extend([eq] * expr.numel())

    for k in range(N + 1):
        w.append(X[k])
        w0.append(X0[:, k])
        lbw.append(xlo)
        ubw.append(xhi)
        if k == 0:
            add(X[0][fixed] - x0[fixed], 0.0, 0.0, True)
        if k < N:
            w.append(U[k])
            w0.append(U0[:, k])
            lbw.append(u_lo)
            ubw.append(u_hi)
            add(X[k + 1] - xf[:, k], 0.0, 0.0, True)
            if path:
                add(ca.vec(g[:, k * steps:(k + 1) * steps] / row_scale), np.tile(lo, steps), np.tile(hi, steps), False)
        elif path:
            add(path_f(ocp.horizon, X[-1], ca.DM.zeros(ocp.model.nu), Pm[:, -1]) / scale, lo, hi, False)
    nlp = {"x": ca.vertcat(*w), "p": P, "f": J, "g": ca.vertcat(*gs)}
    data = {"x0": np.concatenate(w0), "lbx": np.concatenate(lbw), "ubx": np.concatenate(ubw),
            "lbg": np.concatenate(lbg), "ubg": np.concatenate(ubg), "p": parameter_vector(ocp)}
    return nlp, data, equality


def nlp_seconds(stats):
    return float(sum(v for k, v in stats.items() if k.startswith("t_wall_nlp")))


def ipopt_timers(path):
    """IPOPT's timers of the last solve in its output file."""
    text = Path(path).read_text(errors="replace")
    block = text.rsplit("Total number of variables", 1)[-1]
    out = {}
    for key, name in TIMERS.items():
        m = re.search(rf"^\s*{name}\.*:\s*\S+\s*\(sys:\s*\S+\s*wall:\s*([0-9.eE+-]+)\)", block, re.M)
        out[key] = float(m.group(1)) if m else None
    m = re.search(r"Total seconds in IPOPT \(w/o function evaluations\)\s*=\s*([0-9.eE+-]+)", block)
    out["ipopt_own_s"] = float(m.group(1)) if m else None
    out["omp_messages"] = sorted(set(re.findall(r"^.*OMP.*$", text, re.M)))
    return out


def load1():
    la = load_average()
    return la[0] if la else None


def libgomp_loaded():
    """Whether an OpenMP runtime is mapped into this process (SPRAL built with OpenMP
    would bring one)."""
    try:
        return any("gomp" in line or "libomp" in line for line in Path("/proc/self/maps").read_text().splitlines())
    except OSError:
        return None


def rounds_order(names, r):
    return list(names) if r % 2 == 0 else list(reversed(names))


# ---- workers (one fresh process per horizon) --------------------------------------------
def ipopt_worker(horizon_s, repeats, names, tmp):
    from offshore_ocp.ocp.multiple_shooting import MultipleShooting
    out = {"horizon_s": horizon_s, "load_at_start": load_average(),
           "env": {k: os.environ.get(k) for k in SPRAL_ENV}, "variants": {}}
    t = time.perf_counter()
    ocp = aframe_sea(horizon_s)
    out["problem_s"], out["intervals"] = time.perf_counter() - t, ocp.intervals
    solvers = {}
    for name, options in VARIANTS:
        if name not in names:
            continue
        entry = out["variants"][name] = {"options": options, "runs": []}
        log = Path(tmp) / f"ipopt_{len(solvers)}.txt"
        try:
            t = time.perf_counter()
            problem = scale_path_rows(aframe_sea(horizon_s)) if name == SCALED else ocp
            solvers[name] = (MultipleShooting(problem, "ipopt", {**options, "ipopt.tol": TOL,
                                                             "ipopt.output_file": str(log),
                                                             "ipopt.file_print_level": 3,
                                                             "ipopt.print_timing_statistics": "yes"}), log)
            entry["build_s"] = time.perf_counter() - t
        except Exception as e:     # recorded, the others go on
            entry["error"] = f"build: {type(e).__name__}: {e}"
    for r in range(repeats):
        for name in rounds_order(solvers, r):
            ms, log = solvers[name]
            run = {"round": r}
            try:
                result = ms.solve()
                st = ms.nlpsol.stats()
                run.update(solve_s=result.stats["solve_time_s"], nlp_s=nlp_seconds(st),
                           iterations=result.stats["iterations"], objective=float(result.objective),
                           status=result.stats["status"], success=result.stats["success"], **ipopt_timers(log))
                run["outside_s"] = run["solve_s"] - run["nlp_s"]
            except Exception as e:
                run["error"] = f"{type(e).__name__}: {e}"
            run["load1"] = load1()
            out["variants"][name]["runs"].append(run)
    out["libgomp_loaded"] = libgomp_loaded()
    out["load_at_end"] = load_average()
    return out


def fatrop_worker(horizon_s, repeats, extras):
    import casadi as ca

    from offshore_ocp.ocp.multiple_shooting import MultipleShooting
    out = {"horizon_s": horizon_s, "load_at_start": load_average(), "runs": []}
    ocp = aframe_sea(horizon_s)
    out["intervals"] = ocp.intervals
    t = time.perf_counter()
    ms = MultipleShooting(ocp, "ipopt", {"ipopt.tol": TOL})
    out["ms_build_s"] = time.perf_counter() - t
    out["ms_threads"] = ms.threads
    ms1 = MultipleShooting(ocp, "ipopt", {"ipopt.tol": TOL}, threads=1)
    z0 = ms.initial_guess()
    t = time.perf_counter()
    nlp, data, equality = stage_nlp(ocp, z0)
    out["stage_nlp_s"] = time.perf_counter() - t

    def fatrop(nlp, equality, tol=TOL):
        return ca.nlpsol("fatrop", "fatrop", nlp, {"expand": True, "print_time": False, "structure_detection": "auto",
                                                   "equality": equality, "fatrop": {**FATROP, "tol": tol}})

    def solve(solver, data):
        t = time.perf_counter()
        sol = solver(**data)
        elapsed = time.perf_counter() - t
        st = solver.stats()
        return {"solve_s": elapsed, "nlp_s": nlp_seconds(st), "outside_s": elapsed - nlp_seconds(st),
                "iterations": int(st.get("iter_count", -1)), "objective": float(sol["f"]),
                "status": str(st.get("return_status")), "success": bool(st.get("success", False)),
                "unified_status": str(st.get("unified_return_status"))}

    t = time.perf_counter()
    solver = fatrop(nlp, equality)
    out["fatrop_build_s"] = time.perf_counter() - t
    out["peak_memory_mb_after_build"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    out["load_after_build"] = load1()
    for r in range(repeats):
        for name in rounds_order(("fatrop", "ipopt_ms", "ipopt_ms_1_thread"), r):
            run = {"round": r, "solver": name}
            try:
                if name == "fatrop":
                    run.update(solve(solver, data))
                else:
                    transcription = ms if name == "ipopt_ms" else ms1
                    result = transcription.solve()
                    st = transcription.nlpsol.stats()
                    run.update(solve_s=result.stats["solve_time_s"], nlp_s=nlp_seconds(st),
                               iterations=result.stats["iterations"], objective=float(result.objective),
                               status=result.stats["status"], success=result.stats["success"])
                    run["outside_s"] = run["solve_s"] - run["nlp_s"]
            except Exception as e:
                run["error"] = f"{type(e).__name__}: {e}"
            run["load1"] = load1()
            out["runs"].append(run)
    del solver
    checks = out["checks"] = {}

    def check(name, make, data):
        entry = checks[name] = {}
        try:
            t = time.perf_counter()
            s = make()
            entry["build_s"] = time.perf_counter() - t
            entry.update(solve(s, data))
        except Exception as e:
            entry["error"] = f"{type(e).__name__}: {e}"
        entry["load1"] = load1()

    def ipopt(nlp, tol=TOL):
        return ca.nlpsol("ipopt_stage", "ipopt", nlp, {"print_time": False, "ipopt.tol": tol, "ipopt.print_level": 0,
                                                        "ipopt.sb": "yes"})

    check("ipopt, stage-ordered NLP (fatrop's)", lambda: ipopt(nlp), data)
    if extras:
        nlp_u, data_u, eq_u = stage_nlp(ocp, z0, scaled=False)
        check("ipopt, stage-ordered NLP, tension rows not scaled", lambda: ipopt(nlp_u), data_u)
        check("fatrop, tension rows not scaled", lambda: fatrop(nlp_u, eq_u), data_u)
        check("fatrop, tol 1e-12", lambda: fatrop(nlp, equality, 1e-12), data)
        check("ipopt, stage-ordered NLP (fatrop's), tol 1e-12", lambda: ipopt(nlp, 1e-12), data)
        entry = checks["multiple shooting + ipopt, tol 1e-12"] = {}
        try:
            result = MultipleShooting(ocp, "ipopt", {"ipopt.tol": 1e-12}).solve()
            entry.update(solve_s=result.stats["solve_time_s"], iterations=result.stats["iterations"],
                         objective=float(result.objective), status=result.stats["status"],
                         success=result.stats["success"])
        except Exception as e:
            entry["error"] = f"{type(e).__name__}: {e}"
        entry["load1"] = load1()
    out["peak_memory_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    out["load_at_end"] = load_average()
    return out


def worker_main(argv):
    import argparse
    ap = argparse.ArgumentParser()
    ap.add_argument("--worker", choices=("ipopt", "fatrop"))
    ap.add_argument("--horizon", type=float)
    ap.add_argument("--repeats", type=int)
    ap.add_argument("--variants", default="")
    ap.add_argument("--extras", action="store_true")
    ap.add_argument("--result")
    a = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        if a.worker == "ipopt":
            out = ipopt_worker(a.horizon, a.repeats, a.variants.split("|"), tmp)
        else:
            out = fatrop_worker(a.horizon, a.repeats, a.extras)
    Path(a.result).write_text(json.dumps(out))


def fresh(kind, horizon_s, repeats, variants=(), extras=False, env=None):
    """One worker in a fresh interpreter; its figures, or {"error": ...}."""
    args = ["--worker", kind, "--horizon", horizon_s, "--repeats", repeats,
            "--variants", "|".join(variants)] + (["--extras"] if extras else [])
    start = time.perf_counter()
    try:
        out, printed = fresh_run("linear_solvers", args, env=env, timeout=WORKER_TIMEOUT_S, result_option="--result")
    except subprocess.TimeoutExpired:
        return {"error": f"timed out after {WORKER_TIMEOUT_S} s", "horizon_s": horizon_s}
    except FreshRunError as err:
        return {"error": str(err), "horizon_s": horizon_s, "wall_s": time.perf_counter() - start}
    out["wall_s"] = time.perf_counter() - start
    out["stdout_omp_lines"] = sorted({ln for ln in printed.splitlines() if "OMP" in ln})
    return out


# ---- summaries --------------------------------------------------------------------------
def med(runs, key):
    vals = [r[key] for r in runs if r.get(key) is not None and "error" not in r]
    return float(np.median(vals)) if vals else None


def load_range(runs):
    vals = [r["load1"] for r in runs if r.get("load1") is not None]
    return (min(vals), max(vals)) if vals else None


def paired_ratio(runs_a, runs_b, key):
    """Median over rounds of a/b (the same round's runs)."""
    b = {r["round"]: r for r in runs_b if "error" not in r}
    ratios = [r[key] / b[r["round"]][key] for r in runs_a if "error" not in r and r["round"] in b
              and b[r["round"]][key]]
    return float(np.median(ratios)) if ratios else None


def summarize_ipopt(case):
    rows = []
    if "error" in case:
        return rows
    ref = case["variants"].get("mumps", {}).get("runs", [])
    for name, v in case["variants"].items():
        runs = [r for r in v.get("runs", []) if "error" not in r]
        ok = runs[0] if runs else {}
        rows.append({"variant": name, "intervals": case["intervals"], "error": v.get("error") or next(
            (r["error"] for r in v.get("runs", []) if "error" in r), None),
            "status": ok.get("status"), "iterations": ok.get("iterations"), "objective": ok.get("objective"),
            "n": len(runs), **{k: med(runs, k) for k in ("solve_s", "nlp_s", "outside_s", "linear_solver_s",
                                                          "symbolic_factorization_s", "factorization_s",
                                                          "ipopt_own_s")},
            "outside_vs_mumps": paired_ratio(runs, ref, "outside_s"),
            "solve_vs_mumps": paired_ratio(runs, ref, "solve_s"), "load": load_range(v.get("runs", []))})
    return rows


def summarize_fatrop(case):
    if "error" in case:
        return {"intervals": int(case["horizon_s"] * 10), "error": case["error"]}
    by = {name: [r for r in case["runs"] if r["solver"] == name]
          for name in ("fatrop", "ipopt_ms", "ipopt_ms_1_thread")}
    ok_m = [r for r in by["ipopt_ms"] if "error" not in r]
    ref = ok_m[0]["objective"] if ok_m else None

    def rel(obj, ref_obj):
        return abs(obj - ref_obj) / abs(ref_obj) if obj is not None and ref_obj else None

    def solver(runs):
        ok = [r for r in runs if "error" not in r]
        first = ok[0] if ok else {}
        return {"n": len(ok), "status": first.get("status"), "success": first.get("success"),
                "iterations": first.get("iterations"), "objective": first.get("objective"),
                "objective_rel_to_ms": rel(first.get("objective"), ref),
                "error": next((r["error"] for r in runs if "error" in r), None),
                **{k: med(ok, k) for k in ("solve_s", "nlp_s", "outside_s")}, "load": load_range(runs)}
    checks, raw = {}, case.get("checks", {})
    tight = raw.get("multiple shooting + ipopt, tol 1e-12", {}).get("objective")
    for name, c in raw.items():
        checks[name] = {**c, "objective_rel_to_ms": rel(c.get("objective"), tight if "1e-12" in name else ref)}
    return {
        "intervals": case["intervals"], "fatrop_build_s": case["fatrop_build_s"], "ms_build_s": case["ms_build_s"],
        "ms_threads": case.get("ms_threads"), "stage_nlp_s": case["stage_nlp_s"],
        "peak_memory_mb": case["peak_memory_mb_after_build"], "load_after_build": case.get("load_after_build"),
        **{name: solver(runs) for name, runs in by.items()},
        "solve_fatrop_vs_ms": paired_ratio(by["fatrop"], by["ipopt_ms"], "solve_s"),
        "solve_fatrop_vs_ms_1_thread": paired_ratio(by["fatrop"], by["ipopt_ms_1_thread"], "solve_s"),
        "outside_fatrop_vs_ms": paired_ratio(by["fatrop"], by["ipopt_ms"], "outside_s"), "checks": checks}


def extrapolate(fatrop_rows, n=6000):
    """Build time and peak memory at ``n`` intervals from a straight line through the
    measured ones."""
    rows = [r for r in fatrop_rows if "error" not in r]
    if len(rows) < 2:
        return None
    N = np.array([r["intervals"] for r in rows], dtype=float)
    fit = {}
    for key in ("fatrop_build_s", "peak_memory_mb"):
        a, b = np.polyfit(N, [r[key] for r in rows], 1)
        fit[key] = float(a * n + b)
    fit["intervals"] = n
    return fit


# ---- the run ----------------------------------------------------------------------------
def main():
    if "--worker" in sys.argv:
        worker_main(sys.argv[1:])
        return
    if "--render" in sys.argv:      # the .md again from a run's .json (no measuring)
        render(Path(sys.argv[sys.argv.index("--render") + 1]))
        return

    def extra(ap):
        ap.add_argument("--repeats", type=int, default=None, help="paired rounds (default 3, --quick 2)")
        ap.add_argument("--fatrop-6000", action="store_true", help="also build fatrop's NLP at 6000 intervals")
    args, command = arguments("linear_solvers.py", __doc__, "600 and 1200 intervals, MUMPS and SPRAL, fatrop at 600",
                              extra=extra)
    repeats = args.repeats or (2 if args.quick else 3)
    load0, start = load_average(), time.perf_counter()
    horizons = HORIZONS[:2] if args.quick else HORIZONS
    names = QUICK_VARIANTS if args.quick else tuple(n for n, _ in VARIANTS)
    ipopt_cases, fatrop_cases, env_cases = [], [], []
    for h in horizons:
        case = fresh("ipopt", h, repeats, names)
        ipopt_cases.append(case)
        report_ipopt(case)
    if not args.quick:
        case = fresh("ipopt", 300.0, repeats, ("mumps", "spral"), env=SPRAL_ENV)
        env_cases.append(case)
        report_ipopt(case, " (OMP_CANCELLATION, OMP_PROC_BIND)")
    fat_horizons = (60.0,) if args.quick else (60.0, 120.0, 300.0) + ((600.0,) if args.fatrop_6000 else ())
    for h in fat_horizons:
        case = fresh("fatrop", h, 1 if args.quick else repeats, extras=(h == 60.0 and not args.quick))
        fatrop_cases.append(case)
        s = summarize_fatrop(case)
        if "error" in s:
            print(f"fatrop {s['intervals']}: FAILED {s['error']}", file=sys.stderr, flush=True)
        else:
            print(f"fatrop {s['intervals']}: build {s['fatrop_build_s']:.1f} s, solve {s['fatrop']['solve_s']}, "
                  f"{s['fatrop']['iterations']} iterations, ms solve {s['ipopt_ms']['solve_s']}", file=sys.stderr,
                  flush=True)
    total = time.perf_counter() - start
    env = environment(command, load0, load_average())
    write(args, env, ipopt_cases, env_cases, fatrop_cases, total)


def render(path):
    import argparse
    data = json.loads(path.read_text())
    total = data.get("total_s")
    if total is None:       # a results file without total_s: the .md states it
        m = re.search(r"total runtime: ([0-9.]+) s", path.with_suffix(".md").read_text())
        total = float(m.group(1)) if m else float("nan")
    args = argparse.Namespace(out_dir=str(path.parent), quick=path.stem.endswith("_quick"))
    raw = data["raw"]
    write(args, data["environment"], raw["ipopt"], raw["spral_env"], raw["fatrop"], total)


def report_ipopt(case, label=""):
    if "error" in case:
        print(f"ipopt {case['horizon_s']:g} s{label}: FAILED {case['error']}", file=sys.stderr, flush=True)
        return
    for row in summarize_ipopt(case):
        print(f"ipopt {row['intervals']}{label} {row['variant']}: solve {row['solve_s']}, outside {row['outside_s']}, "
              f"linear solver {row['linear_solver_s']}, {row['iterations']} iterations", file=sys.stderr, flush=True)


def fmt(v, spec=".2f", none="-"):
    return none if v is None else format(v, spec)


def fmt_load(rng):
    return "-" if not rng else f"{rng[0]:.2f}-{rng[1]:.2f}"


def write(args, env, ipopt_cases, env_cases, fatrop_cases, total):
    from offshore_ocp.io.results import write_json
    out = Path(args.out_dir) / ("linear_solvers_quick" if args.quick else "linear_solvers")
    out.parent.mkdir(parents=True, exist_ok=True)
    ipopt_rows = [row for c in ipopt_cases for row in summarize_ipopt(c)]
    env_rows = [row for c in env_cases for row in summarize_ipopt(c)]
    fatrop_rows = [summarize_fatrop(c) for c in fatrop_cases]
    fit = None if any(r["intervals"] == 6000 for r in fatrop_rows if "error" not in r) else extrapolate(fatrop_rows)
    write_json(out.with_suffix(".json"), {
        "environment": env, "tol": TOL, "variants": dict(VARIANTS), "fatrop_options": FATROP,
        "ipopt": ipopt_rows, "spral_env": env_rows, "fatrop": fatrop_rows, "fatrop_6000_extrapolated": fit,
        "total_s": total, "raw": {"ipopt": ipopt_cases, "spral_env": env_cases, "fatrop": fatrop_cases}})
    failed = [c for c in ipopt_cases + env_cases + fatrop_cases if "error" in c]
    lines = ["# Offline OCPs: IPOPT's linear solvers and fatrop", ""] + header_lines(env, total) + [
        "", "The A-frame in a sea state (problems/aframe_heave.yaml, Hs 2.5 m, Tp 9 s, seed 1), 10 intervals per "
        f"second, tol {TOL:g}; every horizon in a fresh process, the problem built once. Times are wall-clock "
        "medians over paired rounds (every variant once per round, the order reversed every other round); "
        "'vs mumps' is the median over rounds of the ratio to the same round's MUMPS run. The load column is "
        "the 1-minute load average over the variant's runs (2 cores, shared machine: above ~1 the timings are "
        "inflated, which the paired ratios are less sensitive to)."]
    if failed:
        lines += ["", "Failed cases: " + "; ".join(f"{c.get('horizon_s')} s: {c['error']}" for c in failed)]
    lines += ipopt_table(ipopt_rows, "## IPOPT (multiple shooting): linear solvers", (
        "function evaluations: the sum of the `t_wall_nlp_*` stats; outside: solve minus that (IPOPT's own work); "
        "linear solver: IPOPT's timer StdAugSystemSolverMultiSolve (ordering, scaling, factorizations, back "
        "solves)."))
    lines += spral_section(env_rows, ipopt_cases, env_cases)
    lines += fatrop_section(fatrop_rows, fit)
    lines += verdict(ipopt_rows, fatrop_rows, fit)
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print(f"wrote {out}.md/.json ({total:.0f} s)", file=sys.stderr)


def ipopt_table(rows, title, note):
    lines = ["", title, "", note, "",
             "| intervals | linear solver | status | iterations | objective | solve [s] | function evaluations [s] | "
             "outside [s] | linear solver [s] | outside vs mumps | solve vs mumps | runs | load (1 min) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if r["error"] and not r["n"]:
            lines.append(f"| {r['intervals']} | {r['variant']} | FAILED: {r['error']} |" + " |" * 10)
            continue
        lines.append(f"| {r['intervals']} | {r['variant']} | {r['status']} | {r['iterations']} | "
                     f"{fmt(r['objective'], '.10g')} | {fmt(r['solve_s'])} | {fmt(r['nlp_s'])} | "
                     f"{fmt(r['outside_s'])} | {fmt(r['linear_solver_s'])} | {fmt(r['outside_vs_mumps'])} | "
                     f"{fmt(r['solve_vs_mumps'])} | {r['n']} | {fmt_load(r['load'])} |")
    return lines


def spral_section(env_rows, ipopt_cases, env_cases):
    gomp = [c.get("libgomp_loaded") for c in ipopt_cases + env_cases if "error" not in c]
    msgs = set()
    for c in ipopt_cases + env_cases:
        if "error" not in c:
            msgs.update(c.get("stdout_omp_lines", []))
            msgs.update(x for v in c["variants"].values() for r in v.get("runs", []) for x in r.get("omp_messages", []))
    msgs = sorted(msgs)
    lines = ["", "## SPRAL and OpenMP", "",
             f"- an OpenMP runtime mapped into the solving processes after SPRAL ran: {gomp} (this CasADi's "
             "libipopt links no libgomp; its SPRAL carries its own serial `omp_get_*` stubs, so SPRAL runs on "
             "one thread and the OMP_* variables have nothing to act on)",
             f"- SPRAL's messages mentioning OMP (IPOPT's output file, the process's stdout/stderr): "
             f"{msgs if msgs else 'none'}",
             "- ma27/ma57/ma77/ma86/ma97 (HSL) and pardiso: IPOPT fails to load libhsl.so / libpardiso.so "
             "(`DYNAMIC_LIBRARY_FAILURE`, 'Library loading failure'), pardisomkl is no option value in this build: "
             "MUMPS and SPRAL are the linear solvers there are."]
    if env_rows:
        title = "### 3000 intervals again, started with OMP_CANCELLATION=TRUE OMP_PROC_BIND=TRUE"
        lines += ipopt_table(env_rows, title, "Same columns as above.")
    return lines


def fatrop_section(rows, fit):
    lines = ["", "## fatrop on the stage-ordered NLP", "",
             "The NLP of `stage_nlp` (w = x_0, u_0, ..., x_N; x_0 = its fixed values, then per interval the "
             "continuity and the rope-tension bound at both RK4 steps, divided by the load's weight; "
             "`structure_detection` auto, `expand` True, fatrop tol 1e-8), from MultipleShooting's start point. "
             "Paired with it in the same process: multiple shooting + IPOPT + MUMPS (its own derivatives). "
             "fatrop evaluates CasADi's derivatives of the expanded NLP (its interface takes no Hessian or "
             "Jacobian function), so its 'function evaluations' are not the project's; 'outside' is fatrop's own "
             "work (its Riccati-based linear algebra, line search). Build: the nlpsol (expansion, derivatives, "
             "structure detection); peak memory: the process's maximum resident set after the build.", "",
             "MS: multiple shooting + IPOPT + MUMPS with the intervals evaluated on its default threads, and on one "
             "thread (fatrop's evaluations run on one); ratios are paired medians.", "",
             "| intervals | fatrop build [s] | peak memory [MB] | fatrop status | iterations | fatrop solve [s] | "
             "function evaluations [s] | outside [s] | objective rel. to MS | MS build [s] | MS iterations | "
             "MS solve [s] | MS function evaluations [s] | MS outside [s] | MS 1 thread: solve [s] | "
             "MS 1 thread: function evaluations [s] | solve fatrop/MS | solve fatrop/MS 1 thread | outside fatrop/MS | "
             "load (1 min) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if "error" in r:
            lines.append(f"| {r['intervals']} | FAILED: {r['error']} |" + " |" * 18)
            continue
        f, m, m1 = r["fatrop"], r["ipopt_ms"], r["ipopt_ms_1_thread"]
        loads = [v for x in (f, m, m1) for v in (x["load"] or ())] + (
            [r["load_after_build"]] if r["load_after_build"] else [])
        status = (f"{f['status']} ({'success' if f['success'] else 'not success'})" if f["n"]
                  else f"FAILED {f['error']}")
        lines.append(f"| {r['intervals']} | {fmt(r['fatrop_build_s'], '.1f')} | {fmt(r['peak_memory_mb'], '.0f')} | "
                     f"{status} | {f['iterations']} | {fmt(f['solve_s'])} | {fmt(f['nlp_s'])} | "
                     f"{fmt(f['outside_s'])} | {fmt(f['objective_rel_to_ms'], '.1e')} | {fmt(r['ms_build_s'])} | "
                     f"{m['iterations']} | {fmt(m['solve_s'])} | {fmt(m['nlp_s'])} | {fmt(m['outside_s'])} | "
                     f"{fmt(m1['solve_s'])} | {fmt(m1['nlp_s'])} | {fmt(r['solve_fatrop_vs_ms'])} | "
                     f"{fmt(r['solve_fatrop_vs_ms_1_thread'])} | {fmt(r['outside_fatrop_vs_ms'])} | "
                     f"{fmt_load((min(loads), max(loads)) if loads else None)} |")
    if fit:
        lines += ["", f"6000 intervals: not built (`--fatrop-6000` builds it). A straight line through the measured "
                  f"builds gives about {fit['fatrop_build_s']:.0f} s and {fit['peak_memory_mb'] / 1024:.1f} GB peak "
                  "memory there."]
    lines += ["", "### Checks", "",
              "Once per horizon, IPOPT on the very same stage-ordered NLP (MX, not expanded: CasADi's derivatives "
              "through the mapped interval, slow but the same problem); at 600 intervals also the variants named.",
              "", "| intervals | case | build [s] | solve [s] | iterations | status | objective | objective rel. to MS "
              "at the same tol | load (1 min) |", "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if "error" in r:
            continue
        for name, c in r["checks"].items():
            if "error" in c:
                lines.append(f"| {r['intervals']} | {name} | FAILED: {c['error']} | | | | | | |")
                continue
            lines.append(f"| {r['intervals']} | {name} | {fmt(c.get('build_s'), '.1f')} | {fmt(c.get('solve_s'))} | "
                         f"{c.get('iterations')} | {c.get('status')} | {fmt(c.get('objective'), '.12g')} | "
                         f"{fmt(c.get('objective_rel_to_ms'), '.1e')} | {fmt(c.get('load1'))} |")
    return lines


def verdict(ipopt_rows, fatrop_rows, fit):
    """The verdict and the recommendation, from the numbers above."""
    by = {(r["intervals"], r["variant"]): r for r in ipopt_rows}
    ns = sorted({r["intervals"] for r in ipopt_rows})
    lines = ["", "## Verdict", "",
             "IPOPT's own work is serial and the steadiest figure here; the function evaluations run on the "
             "interval map's threads and slow down by up to 2x whenever another job holds a core (compare the "
             "same N across variants), so the solve ratios scatter more than the 'outside' ones.", ""]

    def ratios(variant, key):
        return [(n, by[(n, variant)][key]) for n in ns if (n, variant) in by and by[(n, variant)][key] is not None]
    spral = ratios("spral", "outside_vs_mumps")
    spral_solve = ratios("spral", "solve_vs_mumps")
    if spral:
        lines.append("- SPRAL against MUMPS (SPRAL/MUMPS): IPOPT's own work " + ", ".join(
            f"x{v:.2f} ({n})" for n, v in spral) + "; solve " + ", ".join(f"x{v:.2f} ({n})" for n, v in spral_solve)
            + ". The difference is SPRAL's analyse + factorize (its timer), on one thread in this build.")
    for name, _ in VARIANTS:
        if name in ("mumps", "spral", SCALED):
            continue
        vals = ratios(name, "outside_vs_mumps")
        if vals:
            lines.append(f"- {name}: IPOPT's own work vs MUMPS' defaults " + ", ".join(
                f"x{v:.2f} ({n})" for n, v in vals) + ".")
    scaled = [(n, by[(n, SCALED)]) for n in ns if (n, SCALED) in by and by[(n, SCALED)]["n"]]
    if scaled:
        lines.append("- Not a linear-solver option, for comparison: the path rows divided by their Bound's scale "
                     "(the rope tension by the load's weight) before multiple shooting: " + ", ".join(
                         f"{r['iterations']} vs {by[(n, 'mumps')]['iterations']} iterations, solve "
                         f"x{fmt(r['solve_vs_mumps'])} ({n})" for n, r in scaled if (n, "mumps") in by) + ".")
    m = by.get((ns[-1], "mumps")) if ns else None
    if m and m["solve_s"]:
        share = m["linear_solver_s"] and 100 * m["linear_solver_s"] / m["solve_s"]
        lines.append(f"- Where the time goes with MUMPS at {ns[-1]} intervals: solve {m['solve_s']:.1f} s, function "
                     f"evaluations {m['nlp_s']:.1f} s ({100 * m['nlp_s'] / m['solve_s']:.0f} %), IPOPT's own "
                     f"work {m['outside_s']:.1f} s ({100 * m['outside_s'] / m['solve_s']:.0f} %), of which the "
                     f"linear solver {fmt(m['linear_solver_s'], '.1f')} s ({fmt(share, '.0f')} % of the solve).")
    ok = [r for r in fatrop_rows if "error" not in r and r["fatrop"]["n"] and r["ipopt_ms"]["n"]]
    for r in ok:
        f, ms, ms1 = r["fatrop"], r["ipopt_ms"], r["ipopt_ms_1_thread"]
        lines.append(f"- fatrop at {r['intervals']} intervals: solve {f['solve_s']:.2f} s against "
                     f"{ms['solve_s']:.2f} s (x{fmt(r['solve_fatrop_vs_ms'])}; against one-thread MS "
                     f"{fmt(ms1['solve_s'])} s, "
                     f"x{fmt(r['solve_fatrop_vs_ms_1_thread'])}), {f['iterations']} vs {ms['iterations']} "
                     f"iterations, its own work {f['outside_s']:.2f} s vs IPOPT's {ms['outside_s']:.2f} s "
                     f"(x{fmt(r['outside_fatrop_vs_ms'])}); build {r['fatrop_build_s']:.0f} s vs "
                     f"{r['ms_build_s']:.2f} s, {r['peak_memory_mb'] / 1024:.1f} GB.")
    if fit:
        lines.append(f"- fatrop at {fit['intervals']} intervals, extrapolated: build about "
                     f"{fit['fatrop_build_s']:.0f} s, {fit['peak_memory_mb'] / 1024:.1f} GB peak memory.")
    lines += ["", "Recommendation:", ""]
    if spral_solve:
        wins = all(v < 0.9 for _, v in spral) and all(v < 0.97 for _, v in spral_solve)
        lo, hi = min(v for _, v in spral_solve), max(v for _, v in spral_solve)
        lines.append(("- Switch to SPRAL" if wins else "- Keep MUMPS") + f": SPRAL's solves take x{lo:.2f}-x{hi:.2f} "
                     "MUMPS'" + ("." if wins else ", and there is no HSL solver in this build to try instead."))
    gains = [(by[(ns[-1], name)]["outside_s"], name) for name, o in VARIANTS
             if o.get("ipopt.linear_solver") == "mumps" and name not in ("mumps", SCALED) and (ns[-1], name) in by
             and by[(ns[-1], name)]["outside_s"] is not None] if ns else []
    if gains and m and m["outside_s"]:
        best_s, best = min(gains)
        lines.append(f"- MUMPS' options: the best, {best}, saves {m['outside_s'] - best_s:.2f} s of IPOPT's own "
                     f"work at {ns[-1]} intervals ({100 * (m['outside_s'] - best_s) / m['solve_s']:.0f} % of the "
                     "solve): "
                     "not worth a change of default on this evidence.")
    if scaled and m:
        r = by.get((ns[-1], SCALED))
        if r and r["solve_vs_mumps"]:
            lines.append(f"- Larger than any linear-solver choice: scaling the path rows in the transcription "
                         f"(x{r['solve_vs_mumps']:.2f} solve at {ns[-1]} intervals, {r['iterations']} iterations).")
    if ok:
        r = ok[-1]
        f, ms = r["fatrop"], r["ipopt_ms"]
        total_f, total_m = r["fatrop_build_s"] + f["solve_s"], r["ms_build_s"] + ms["solve_s"]
        if total_f < total_m:
            lines.append(f"- Offer fatrop: at {r['intervals']} intervals build + solve {total_f:.1f} s against "
                         f"{total_m:.1f} s.")
        else:
            lines.append(f"- Do not offer fatrop for the offline OCPs: at {r['intervals']} intervals build + solve "
                         f"{total_f:.0f} s against {total_m:.1f} s for multiple shooting + IPOPT. Its own work is "
                         f"x{fmt(r['outside_fatrop_vs_ms'])} IPOPT's, but that is {ms['outside_s']:.1f} s of a "
                         f"{ms['solve_s']:.1f} s solve; CasADi's fatrop interface takes no Hessian or Jacobian "
                         "function, so it is built from the expanded NLP's own derivatives, and that build costs "
                         "far more than the solve could save, growing with N in time and memory.")
    return lines


if __name__ == "__main__":
    main()
