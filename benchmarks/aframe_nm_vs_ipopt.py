"""Benchmark: IPOPT (multiple shooting) vs Nelder-Mead (single shooting) on the A-frame.

    python -m benchmarks.aframe_nm_vs_ipopt [--quick] [--out-dir DIR]

On both problem files (``problems/aframe_heave.yaml`` with drive limits and
``problems/aframe_heave_unlimited.yaml`` without), in one process on one machine:

- IPOPT, direct multiple shooting on the file's 600-interval grid with the default
  piecewise-constant drum acceleration, 2 threads, tol 1e-8; 5 repeats.
- Nelder-Mead (the document's method) on a spline drive of the drum angle (7, 13, 25
  nodes: 6, 12, 24 segments, each dividing the 600 intervals) and on a pseudo-harmonic
  drive (1, 2, 4 harmonics); limits as quadratic penalties; 3 repeats.

The evaluation cap is 1000 evaluations per decision variable, at most 20000 (scipy's
own default is 200 per variable); a run that stops on the cap says so in its status.
Timings are the library's in-process ``time.perf_counter`` build and solve times, and the
tables give the median over repeats. Every repeat rebuilds the problem from its file, and
the script checks that the objective is identical (bit for bit) across repeats.

Writes ``<out-dir>/aframe_nm_vs_ipopt.md`` and ``.json`` (``--quick``: ``*_quick.*``, a
smoke check: one repeat, two NM variants with a 2000-evaluation cap, IPOPT once).
"""
import copy
import math
import statistics
import sys
import time
from pathlib import Path

import yaml
from tqdm import tqdm

from offshore_ocp.devices import build_problem, device_of
from offshore_ocp.io.config import parse_config

from .harness import arguments, environment, header_lines, load_average

ROOT = Path(__file__).resolve().parent.parent
PROBLEMS = {
    "limited": "problems/aframe_heave.yaml",
    "unlimited": "problems/aframe_heave_unlimited.yaml",
}
IPOPT_REPEATS, NM_REPEATS = 5, 3
NM_VARIANTS = [("spline", 7), ("spline", 13), ("spline", 25),
               ("harmonic", 1), ("harmonic", 2), ("harmonic", 4)]
QUICK_VARIANTS = [("spline", 7), ("harmonic", 1)]
EVALS_PER_DECISION, MAX_EVALS = 1000, 20000
QUICK_MAX_EVALS = 2000
HONOURED_TOL = 1e-6          # scaled bound violation counted as "limits honoured"
IPOPT_SOLVE_TARGET_S = 2.0   # target (1)
OBJECTIVE_RATIO_TARGET = 1000.0  # target (2)


# ---- problem setup ------------------------------------------------------------------
def load_data(rel):
    return yaml.safe_load((ROOT / rel).read_text())


def config_for(rel, drive=None, size=None, cap=None):
    """The file's config; for Nelder-Mead with its NM drive replaced by (drive, size)."""
    data = copy.deepcopy(load_data(rel))
    if drive is not None:
        nm = data.setdefault("solver", {}).setdefault("nelder_mead", {})
        nm["drive"] = drive
        if drive == "spline":
            nm["spline"] = {**(nm.get("spline") or {}), "nodes": int(size)}
        else:
            nm["harmonic"] = {**(nm.get("harmonic") or {}), "harmonics": int(size)}
        nm["max_evaluations"] = int(cap)
    return parse_config(data, source=str(ROOT / rel))


def nm_cap(n_decisions, quick):
    if quick:
        return QUICK_MAX_EVALS
    return int(min(MAX_EVALS, EVALS_PER_DECISION * n_decisions))


def nm_decisions(rel, drive, size):
    """Number of NM decision variables for a drive (a cheap build, no solve)."""
    cfg = config_for(rel, drive, size, cap=MAX_EVALS)
    return build_problem(cfg, source=str(ROOT / rel), method="nelder-mead").n_decisions


# ---- one run --------------------------------------------------------------------------
def run_once(rel, method, drive=None, size=None, cap=None):
    """Build from the file, solve, simulate idle; return the raw numbers of one repeat."""
    path = str(ROOT / rel)
    cfg = config_for(rel, drive, size, cap) if method == "nelder-mead" else config_for(rel)
    t0 = time.perf_counter()
    ocp = build_problem(cfg, source=path, method=method)
    setup = time.perf_counter() - t0
    if method == "ipopt":
        assert ocp.intervals == 600, ocp.intervals
        assert all(par.kind == "piecewise_constant" for par in ocp.drive_functions.values())
        ip = cfg.solver.ipopt
        res = ocp.solve(method="ipopt", threads=2,
                        options={"ipopt.tol": ip.tol, "ipopt.max_iter": ip.max_iter,
                                 "ipopt.linear_solver": ip.linear_solver})
    else:
        nm = cfg.solver.nelder_mead
        res = ocp.solve(method="nelder-mead", max_evaluations=nm.max_evaluations,
                        penalty=nm.penalty, progress=None)
    idle = ocp.simulate()
    s = device_of(cfg).problem.summary(ocp, res, idle)
    st = res.stats
    lim = cfg.limits
    r = s["drum_radius_m"]
    # each limit on its own (the library's max_violation is the largest scaled one)
    per_limit = {}
    if lim.rope_speed is not None:
        per_limit["rope_speed"] = max(0.0, s["peak_rope_speed_m_s"] - lim.rope_speed) / lim.rope_speed
    if lim.rope_acceleration is not None:
        per_limit["rope_acceleration"] = (max(0.0, s["peak_rope_acceleration_m_s2"] - lim.rope_acceleration)
                                          / lim.rope_acceleration)
    if lim.min_rope_tension is not None:
        g = ocp.setup.parameters.gravity * ocp.setup.parameters.load_mass
        per_limit["rope_tension"] = max(0.0, lim.min_rope_tension - s["min_rope_tension_N"]) / g
    if lim.drum_starts_at_rest:
        per_limit["drum_at_rest_initial_rope_speed_m_s"] = abs(float(res.x["drum_speed"][0])) * r
    return {
        "objective": float(res.objective),
        "summary": s,
        "n_decisions": int(ocp.n_decisions),
        "drive": {name: par.describe() for name, par in ocp.drive_functions.items()},
        "setup_time_s": setup,
        "build_time_s": float(st["build_time_s"]),
        "solve_time_s": float(st["solve_time_s"]),
        # bounds (scaled) and the drum-at-rest start (m/s; a penalty for Nelder-Mead)
        "max_violation": max(float(st["max_violation"]), max(per_limit.values(), default=0.0)),
        "per_limit_violation": per_limit,
        "status": str(st.get("status")),
        "success": bool(st.get("success")),
        "converged": st.get("converged"),
        "iterations": st.get("iterations"),
        "evaluations": st.get("evaluations"),
        "evaluation_cap": st.get("evaluation_cap"),
        "stats": {k: v for k, v in st.items() if k != "options"},
    }


def aggregate(label, rel, method, drive, size, cap, runs):
    """One table row: the first repeat's numbers, median times, repeat consistency."""
    first = runs[0]
    objectives = [r["objective"] for r in runs]
    identical = all(o == objectives[0] for o in objectives)
    spread = (max(objectives) - min(objectives)) / max(abs(objectives[0]), 1e-300)
    s = first["summary"]
    cap_hit = method == "nelder-mead" and first["evaluations"] >= first["evaluation_cap"]
    return {
        "label": label, "problem": rel, "method": method, "drive": drive, "size": size,
        "n_decisions": first["n_decisions"], "evaluation_cap": cap,
        "objective": first["objective"], "objectives_all": objectives,
        "objective_identical_across_repeats": identical, "objective_relative_spread": spread,
        "residual_amplitude_m": s["residual_amplitude_m"], "idle_amplitude_m": s["idle_amplitude_m"],
        "omega1_m2s": s["omega1_m2s"], "omega2_m": s["omega2_m"],
        "idle_omega1_m2s": s["idle_omega1_m2s"], "idle_omega2_m": s["idle_omega2_m"],
        "peak_rope_speed_m_s": s["peak_rope_speed_m_s"],
        "peak_rope_acceleration_m_s2": s["peak_rope_acceleration_m_s2"],
        "min_rope_tension_N": s["min_rope_tension_N"],
        "max_violation": first["max_violation"],
        "max_violation_all": [r["max_violation"] for r in runs],
        "per_limit_violation": first["per_limit_violation"],
        "iterations": first["iterations"], "evaluations": first["evaluations"],
        "status": first["status"], "success": first["success"], "cap_hit": bool(cap_hit),
        "repeats": len(runs),
        "setup_time_s_median": statistics.median(r["setup_time_s"] for r in runs),
        "build_time_s_median": statistics.median(r["build_time_s"] for r in runs),
        "solve_time_s_median": statistics.median(r["solve_time_s"] for r in runs),
        "build_time_s_all": [r["build_time_s"] for r in runs],
        "solve_time_s_all": [r["solve_time_s"] for r in runs],
        "setup_time_s_all": [r["setup_time_s"] for r in runs],
        "load_1min_after_each_repeat": [r["load_1min_after"] for r in runs],
        "drive_description": first["drive"],
        "stats_first_repeat": first["stats"],
    }


# ---- report -----------------------------------------------------------------------------
def g(v, digits=4):
    if v is None:
        return "-"
    if isinstance(v, float) and not math.isfinite(v):
        return str(v)
    return f"{v:.{digits}g}"


def plural(n, word):
    return f"{n} {word}{'s' if n != 1 else ''}"


def drive_text(drive, size):
    if drive == "spline":
        return f"spline, {size} nodes"
    return f"harmonic, {size} harmonic{'s' if size != 1 else ''}"


def status_text(row):
    if row["method"] == "ipopt":
        return row["status"]
    if row["cap_hit"]:
        return f"evaluation cap hit ({row['evaluation_cap']})"
    return row["status"]


def table(rows):
    head = ("| solver | drive | decisions | objective | residual amp. (m) | Omega1 (m^2 s) "
            "| Omega2 (m) | max bound violation | iterations / evaluations (cap) "
            "| build (s, median) | solve (s, median) | status | objective identical over repeats |")
    sep = "|" + "---|" * head.count(" |")
    lines = [head, sep]
    for r in rows:
        if r["method"] == "ipopt":
            drive, work = "piecewise constant, 600 intervals", f"{r['iterations']} iterations"
        else:
            drive = drive_text(r["drive"], r["size"])
            work = f"{r['evaluations']} evaluations ({r['evaluation_cap']})"
        ident = (f"yes ({r['repeats']}x)" if r["objective_identical_across_repeats"]
                 else f"NO (rel. spread {r['objective_relative_spread']:.1e})")
        lines.append(
            f"| {r['method']} | {drive} | {r['n_decisions']} | {g(r['objective'])} "
            f"| {g(r['residual_amplitude_m'], 3)} | {g(r['omega1_m2s'])} | {g(r['omega2_m'], 3)} "
            f"| {g(r['max_violation'], 2)} | {work} | {r['build_time_s_median']:.3f} "
            f"| {r['solve_time_s_median']:.3f} | {status_text(r)} | {ident} |")
    return "\n".join(lines)


def targets(rows_by_problem):
    """Target checks computed from the rows: list of (name, met or None, text lines)."""
    out = []
    lim = rows_by_problem.get("limited", [])
    unl = rows_by_problem.get("unlimited", [])

    ip = next((r for r in lim if r["method"] == "ipopt"), None)
    if ip is not None:
        met = ip["success"] and ip["solve_time_s_median"] < IPOPT_SOLVE_TARGET_S and ip["max_violation"] <= HONOURED_TOL
        out.append(("(1) IPOPT, limits, 60 s / 600 intervals: median solve time < "
                    f"{IPOPT_SOLVE_TARGET_S:g} s", met, [
                        f"median solve {ip['solve_time_s_median']:.3f} s over {plural(ip['repeats'], 'repeat')} "
                        f"(all: {', '.join(f'{t:.3f}' for t in ip['solve_time_s_all'])} s); "
                        f"build separately: median {ip['build_time_s_median']:.3f} s "
                        f"(+ {ip['setup_time_s_median']:.3f} s model setup in build_problem); "
                        f"status {ip['status']}, {ip['iterations']} iterations, "
                        f"max bound violation {g(ip['max_violation'], 2)}"]))

    ip_u = next((r for r in unl if r["method"] == "ipopt"), None)
    nm_u = [r for r in unl if r["method"] == "nelder-mead"]
    if ip_u is not None and nm_u:
        best = min(nm_u, key=lambda r: r["objective"])
        ratio = best["objective"] / ip_u["objective"] if ip_u["objective"] > 0 else math.inf
        met = ip_u["success"] and ratio >= OBJECTIVE_RATIO_TARGET
        ip_t = ip_u["build_time_s_median"] + ip_u["solve_time_s_median"]
        nm_t = best["build_time_s_median"] + best["solve_time_s_median"]
        out.append((f"(2) no limits: IPOPT objective at least {OBJECTIVE_RATIO_TARGET:g}x lower than "
                    "the best Nelder-Mead objective", met, [
                        f"IPOPT objective {ip_u['objective']:.4g} vs best NM {best['objective']:.4g} "
                        f"({drive_text(best['drive'], best['size'])}, {status_text(best)}): "
                        f"ratio {ratio:.3g}",
                        f"time (build + solve, medians): IPOPT {ip_t:.3f} s "
                        f"({ip_u['build_time_s_median']:.3f} + {ip_u['solve_time_s_median']:.3f}) vs that NM run "
                        f"{nm_t:.3f} s ({best['build_time_s_median']:.3f} + {best['solve_time_s_median']:.3f}); "
                        f"NM / IPOPT = {nm_t / ip_t:.2f}"]))

    nm_l = [r for r in lim if r["method"] == "nelder-mead"]
    if ip is not None and nm_l:
        lines = [f"IPOPT: max bound violation {g(ip['max_violation'], 2)} "
                 f"({'honoured' if ip['max_violation'] <= HONOURED_TOL else 'NOT honoured'})"]
        for r in nm_l:
            worst = max(r["per_limit_violation"].items(), key=lambda kv: kv[1], default=(None, 0.0))
            which = (f"; largest: {worst[0]} {g(worst[1], 2)}" if worst[1] > HONOURED_TOL else "")
            lines.append(f"NM {drive_text(r['drive'], r['size'])}: max bound violation {g(r['max_violation'], 2)} "
                         f"({'honoured' if r['max_violation'] <= HONOURED_TOL else 'NOT honoured'}{which}), "
                         f"objective {r['objective']:.4g}")
        honoured = sum(r["max_violation"] <= HONOURED_TOL for r in nm_l)
        lines.append(f"{honoured} of {len(nm_l)} NM runs honour the limits (scaled violation <= "
                     f"{HONOURED_TOL:g}); IPOPT {'does' if ip['max_violation'] <= HONOURED_TOL else 'does not'}")
        out.append(("(3) limits: max bound violation, Nelder-Mead next to IPOPT", None, lines))
    return out


def format_targets(checks, markdown):
    lines = []
    for name, met, body in checks:
        verdict = "" if met is None else (" -- MET" if met else " -- NOT MET")
        lines.append(f"{'**' if markdown else ''}{name}{verdict}{'**' if markdown else ''}")
        lines += [("- " if markdown else "    ") + b for b in body]
        lines.append("")
    return "\n".join(lines).rstrip() + "\n"


def markdown(env, rows_by_problem, checks, settings, total_s):
    out = [
        "# A-frame heave compensation: Nelder-Mead vs IPOPT",
        "",
        *header_lines(env, total_s),
        "",
        f"IPOPT: multiple shooting, 600 intervals, piecewise-constant drum acceleration, 2 threads, "
        f"tol 1e-8; {plural(settings['ipopt_repeats'], 'repeat')}. Nelder-Mead: single shooting, limits and the "
        f"drum-at-rest start as quadratic penalties (weight {settings['penalty']:g} x idle objective); "
        f"evaluation cap {settings['cap_rule']}; {plural(settings['nm_repeats'], 'repeat')}. Times are medians of the "
        "library's in-process build and solve times (time.perf_counter); every repeat rebuilds the "
        "problem. Max bound violation: largest scaled violation on the integration grid "
        "(0 = limits honoured; NM also counts the drive's initial-state residual). "
        "Objective: the solver's own value (RK4 quadrature, the file's steps_per_interval steps per "
        "interval); the Omega1 column is the trapezoidal rule on the integration grid. The two "
        "differ visibly only where both are at the level of the discretisation error.",
        "",
    ]
    for key, rows in rows_by_problem.items():
        first = rows[0]
        out += [f"## {PROBLEMS[key]}", "",
                f"Idle drum: amplitude {first['idle_amplitude_m']:.4g} m, Omega1 {first['idle_omega1_m2s']:.4g} m^2 s, "
                f"Omega2 {first['idle_omega2_m']:.4g} m. Residual amplitude: half the peak-to-peak load "
                "depth over the second half of the horizon.", "", table(rows), ""]
    out += ["## Targets (computed from the numbers above)", "", format_targets(checks, True)]
    return "\n".join(out)


# ---- main ----------------------------------------------------------------------------------
def plan(quick):
    jobs = []
    for key, rel in PROBLEMS.items():
        jobs.append((key, rel, "ipopt", None, None, None, 1 if quick else IPOPT_REPEATS))
        for drive, size in (QUICK_VARIANTS if quick else NM_VARIANTS):
            cap = nm_cap(nm_decisions(rel, drive, size), quick)
            jobs.append((key, rel, "nelder-mead", drive, size, cap, 1 if quick else NM_REPEATS))
    return jobs


def main(argv=None):
    args, command = arguments("aframe_nm_vs_ipopt.py", __doc__,
                              "smoke check: 1 repeat, 2 NM variants, 2000-evaluation cap", argv)

    load_start = load_average()
    if load_start and load_start[0] > 0.5:
        print(f"warning: load average {load_start[0]} at start; timings will be inflated", file=sys.stderr)
    t_start = time.perf_counter()
    jobs = plan(args.quick)
    total_runs = sum(j[-1] for j in jobs)
    rows_by_problem = {key: [] for key in PROBLEMS}
    bar = tqdm(total=total_runs, desc="benchmark", unit="run", file=sys.stderr,
               disable=not sys.stderr.isatty())
    for key, rel, method, drive, size, cap, repeats in jobs:
        label = "ipopt" if method == "ipopt" else f"nm-{drive}-{size}"
        runs = []
        for i in range(repeats):
            bar.set_postfix_str(f"{key} {label} {i + 1}/{repeats}")
            runs.append(run_once(rel, method, drive, size, cap))
            runs[-1]["load_1min_after"] = (load_average() or [None])[0]
            bar.update(1)
        row = aggregate(label, rel, method, drive, size, cap, runs)
        rows_by_problem[key].append(row)
        line = (f"{key:9s} {label:15s} objective {row['objective']:.4g}  viol {g(row['max_violation'], 2)}  "
                f"build {row['build_time_s_median']:.3f} s  solve {row['solve_time_s_median']:.3f} s  "
                f"{status_text(row)}")
        if not row["objective_identical_across_repeats"]:
            line += f"  WARNING: objective differs across repeats (rel. spread {row['objective_relative_spread']:.1e})"
        tqdm.write(line, file=sys.stdout)
    bar.close()
    total_s = time.perf_counter() - t_start

    checks = targets(rows_by_problem)
    env = environment(command, load_start, load_average())
    penalty = config_for(PROBLEMS["limited"]).solver.nelder_mead.penalty
    settings = {
        "ipopt_repeats": 1 if args.quick else IPOPT_REPEATS,
        "nm_repeats": 1 if args.quick else NM_REPEATS,
        "cap_rule": (f"{QUICK_MAX_EVALS} (quick)" if args.quick else
                     f"{EVALS_PER_DECISION} x decisions, at most {MAX_EVALS}"),
        "penalty": penalty, "honoured_tolerance": HONOURED_TOL, "quick": args.quick,
        "nm_variants": QUICK_VARIANTS if args.quick else NM_VARIANTS,
    }
    out_dir = Path(args.out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    stem = "aframe_nm_vs_ipopt" + ("_quick" if args.quick else "")
    md = markdown(env, rows_by_problem, checks, settings, total_s)
    (out_dir / f"{stem}.md").write_text(md)
    payload = {"environment": env, "settings": settings, "total_runtime_s": total_s,
               "results": rows_by_problem,
               "targets": [{"target": n, "met": m, "details": b} for n, m, b in checks]}
    from offshore_ocp.io.results import write_json  # numpy- and inf-safe JSON
    write_json(out_dir / f"{stem}.json", payload)

    print()
    for key, rows in rows_by_problem.items():
        print(f"{PROBLEMS[key]}")
        print(table(rows))
        print()
    print("Targets (computed from the numbers above)")
    print(format_targets(checks, False))
    print(f"total runtime {total_s:.1f} s; wrote {out_dir / (stem + '.md')} and {out_dir / (stem + '.json')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
