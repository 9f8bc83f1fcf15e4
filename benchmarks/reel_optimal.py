"""Benchmark: the optimal reel-drive moment (multiple shooting + IPOPT) against the
feedforward PI, on the 10-segment reel-lay model over 50 s (section 10.4 extension).

    python -m benchmarks.reel_optimal [--quick] [--continuation F ...] [--out-dir DIR]

Cases: the reference sea (A = 4 deg, T = 8 s, limits not binding for the PI) and the
short sea (A = 4 deg, T = 6 s, power limit binding). Each: the active closed loop (50 Hz,
exact knowledge), then IPOPT over the drive moment on a 0.1 s grid (4 RK4 steps per
interval), started from the closed loop, at most ``--max-iter`` (150) IPOPT iterations,
with the Hessian ``--hessian`` (gauss-newton, or exact: the Lagrangian's).
``--continuation F ...``: the short sea is solved through the power limit x F first
(``solver.continuation``: each stage with ``--hessian``, the last on the exact Hessian).
The short sea is solved on the model with the seabed contact smoothed over ``--smoothing``
(2 cm; ``solver.contact_smoothing_m``; with ``--path-curvature`` also the path limits'
curvature in the Gauss-Newton Hessian) and its moment replayed on the plant; the
reference sea on the plant's own contact. Targets (build + solve): the reference sea under
45 s, the short sea under 2 min. ``--jit``: solver.jit, the interval derivatives compiled
through the disk cache (``$OFFSHORE_OCP_CACHE``; the first run of a model compiles).
``--reference-only``: the reference sea alone.
Writes <out-dir>/reel_optimal.{md,json} (``--quick``: 20 s horizon, *_quick.*; with
``--continuation``: *_continuation.*).
"""
import sys
import time
from pathlib import Path

import yaml

from offshore_ocp.devices.reel_lay import problem as reel_lay
from offshore_ocp.devices.reel_lay.optimal import solve_optimal
from offshore_ocp.io.config import parse_config
from offshore_ocp.io.results import write_json

from .harness import arguments, environment, header_lines, load_average

ROOT = Path(__file__).resolve().parent.parent
TARGETS_S = {8.0: 45.0, 6.0: 120.0}     # build + solve, per sea period
KEYS = ("delta_U_F_kN", "tension_rms_deviation_kN", "delta_omega_E_pct", "peak_power_kW",
        "peak_moment_kNm", "time_at_limits_s")


def config(amplitude, period, horizon, max_iter, hessian, continuation=None, smoothing=None,
           curvature=False, jit=False):
    data = yaml.safe_load((ROOT / "problems/reel_lay.yaml").read_text())
    data["horizon_s"] = horizon
    data["vessel_swaying"].update(amplitude_deg=amplitude, period_s=period)
    data["solver"]["method"] = "ipopt"
    data["solver"]["ipopt"] = {"tol": 1e-6, "max_iter": max_iter, "hessian": hessian,
                               "path_curvature": bool(curvature and hessian == "gauss-newton")}
    data["solver"]["contact_smoothing_m"] = smoothing
    data["solver"]["jit"] = jit
    if continuation:
        data["solver"]["continuation"] = {"power_factors": list(continuation)}
    return parse_config(data)


def options(ap):
    ap.add_argument("--max-iter", type=int, default=150, help="IPOPT iteration cap per case (per stage)")
    ap.add_argument("--hessian", choices=("gauss-newton", "exact"), default="gauss-newton")
    ap.add_argument("--continuation", type=float, nargs="+", default=None, metavar="F",
                    help="power-limit factors (> 1, decreasing) for the short sea")
    ap.add_argument("--smoothing", type=float, default=0.02, metavar="M",
                    help="the short sea's model contact smoothing [m] (0: the plant's own)")
    ap.add_argument("--path-curvature", action="store_true",
                    help="the short sea with the path limits' curvature in the Gauss-Newton Hessian")
    ap.add_argument("--jit", action="store_true",
                    help="solver.jit: the interval derivatives compiled (from the disk cache when filled)")
    ap.add_argument("--reference-only", action="store_true", help="the reference sea (T = 8 s) only")


def main():
    args, command = arguments("reel_optimal.py", __doc__, "20 s horizon instead of 50 s", extra=options)
    horizon = 20.0 if args.quick else 50.0
    load0, start = load_average(), time.perf_counter()
    rows = []
    for A, T in ((4.0, 8.0),) + (() if args.reference_only else ((4.0, 6.0),)):
        short = T == 6.0
        cfg = config(A, T, horizon, args.max_iter, args.hessian, args.continuation if short else None,
                     (args.smoothing or None) if short else None,
                     curvature=short and args.path_curvature, jit=args.jit)
        ocp = reel_lay.build(cfg, "ipopt")
        runs, _ = reel_lay.run_cases(cfg, ocp.setup.lay)
        opt = solve_optimal(ocp, runs["active"], cfg)
        s = opt.summary
        row = {"amplitude_deg": A, "period_s": T,
               "passive": {k: runs["passive"].metrics[k] for k in KEYS},
               "active_pi": {k: runs["active"].metrics[k] for k in KEYS},
               "optimal": {k: s[k] for k in KEYS},
               "optimal_model": {k: s["optimisation_model"][k] for k in KEYS},
               "contact_smoothing_m": s["optimisation_model"]["contact_smoothing_m"],
               "path_curvature": cfg.solver.ipopt.path_curvature,
               "status": s["status"], "iterations": s["iterations"],
               "build_time_s": s["build_time_s"], "solve_time_s": s["solve_time_s"],
               "total_time_s": s["build_time_s"] + s["solve_time_s"],
               "max_bound_violation": s["max_bound_violation"], "nlp_variables": s["nlp_variables"],
               "final_hessian": s["hessian"], "continuation": s["continuation"]}
        rows.append(row)
        print(f"A={A} T={T}: {s['status']} {s['iterations']} it, build {s['build_time_s']:.1f} s, "
              f"solve {s['solve_time_s']:.1f} s; dU_F passive {row['passive']['delta_U_F_kN']:.1f}, "
              f"PI {row['active_pi']['delta_U_F_kN']:.1f}, optimal {row['optimal']['delta_U_F_kN']:.1f} kN",
              file=sys.stderr, flush=True)
    total = time.perf_counter() - start
    env = environment(command, load0, load_average())
    name = ("reel_optimal" + ("_quick" if args.quick else "") + ("_continuation" if args.continuation else "")
            + ("_reference" if args.reference_only else "") + ("_jit" if args.jit else ""))
    out = Path(args.out_dir) / name
    out.parent.mkdir(parents=True, exist_ok=True)
    write_json(out.with_suffix(".json"), {"environment": env, "horizon_s": horizon, "segments": 10,
                                          "interval_s": 0.1, "steps_per_interval": 4,
                                          "targets_s": TARGETS_S, "max_iter": args.max_iter, "hessian": args.hessian,
                                          "jit": args.jit,
                                          "continuation": args.continuation, "cases": rows})
    lines = [f"# Optimal reel-drive moment vs the feedforward PI ({horizon:g} s, 10 segments)", ""]
    lines += header_lines(env, total) + ["",
        "IPOPT over the drive moment (piecewise constant, 0.1 s; 4 RK4 steps per interval; power and "
        "structure-force limits at every step), started from the active closed loop (50 Hz); "
        f"Hessian: {args.hessian}" + ("; solver.jit (the interval derivatives compiled, loaded from the "
                                      "disk cache when an earlier run filled it)" if args.jit else "")
        + (f"; the short sea through the power limit x {', '.join(f'{f:g}' for f in args.continuation)} "
           "first, its last stage on the exact Hessian" if args.continuation else "") + ".",
        "`optimal_model`: the optimum on the optimisation model; `optimal`: its moment replayed "
        "open loop on the plant (converter limiter on, the plant the passive and PI rows ran on). "
        "Model contact smoothing: " + ", ".join(
            f"T = {r['period_s']:g} s: {r['contact_smoothing_m'] * 100:g} cm" for r in rows)
        + " (the plant's: 0.1 cm); path-limit curvature in the Hessian: "
        + ", ".join(f"T = {r['period_s']:g} s: {'yes' if r['path_curvature'] else 'no'}" for r in rows) + ".", "",
        "| sea | case | delta U_F [kN] | RMS tension deviation [kN] | delta omega_E [%] | peak power [kW] | peak "
        "moment [kN m] | at limits [s] |",
        "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        for case in ("passive", "active_pi", "optimal_model", "optimal"):
            m = r[case]
            lines.append(f"| A = {r['amplitude_deg']:g} deg, T = {r['period_s']:g} s | {case} | "
                         f"{m['delta_U_F_kN']:.1f} | {m['tension_rms_deviation_kN']:.1f} | "
                         f"{m['delta_omega_E_pct']:.0f} | "
                         f"{m['peak_power_kW']:.0f} | {m['peak_moment_kNm']:.0f} | {m['time_at_limits_s']:.1f} |")
    lines += ["", "| sea | status | iterations | build [s] | solve [s] | total [s] | target | max violation |",
              "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        target = TARGETS_S[r["period_s"]]
        met = "met" if r["total_time_s"] < target else "missed"
        lines.append(f"| A = {r['amplitude_deg']:g}, T = {r['period_s']:g} | {r['status']} | {r['iterations']} | "
                     f"{r['build_time_s']:.1f} | {r['solve_time_s']:.1f} | {r['total_time_s']:.1f} | "
                     f"< {target:.0f} s: {met} | {r['max_bound_violation']:.1e} |")
    for r in rows:
        for g in r["continuation"]:
            lines.append(f"- A = {r['amplitude_deg']:g}, T = {r['period_s']:g}, stage with the power limit x "
                         f"{g['power_factor']:g} ({g['power_limit_kW']:.0f} kW, {g['hessian']}): {g['status']}, "
                         f"{g['iterations']} iterations, {g['build_time_s'] + g['solve_time_s']:.1f} s, "
                         f"delta U_F {g['delta_U_F_kN']:.1f} kN (included in the totals above; the last "
                         f"stage on the {r['final_hessian']} Hessian)")
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print(f"wrote {out}.md/.json ({total:.0f} s)", file=sys.stderr)


if __name__ == "__main__":
    main()
