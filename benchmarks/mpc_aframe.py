"""Benchmark: closed-loop heave compensation of the A-frame on the supply vessel's stern:
MPC (every solver x predictor), feedforward + PID, and the open-loop drive.

    python -m benchmarks.mpc_aframe [--quick] [--realtime | --predictors] [--out-dir DIR]

Sea: Hs 2.5 m, Tp 9 s, head seas (problems/aframe_mpc.yaml), 10 minutes at 10 Hz; plant
rope stiffness -20 %, load mass +10 %, every measurement 0.1 s late; rope speed <= 2.5 m/s,
acceleration <= 2 m/s^2. Targets: efficiency >= 95 % with the predictor; per-step solve
median < 10 ms and 99th percentile < 30 ms; limits never violated.
Then the real-time table (benchmarks/_realtime.py): the MPC as sqp-rti with each QP solver,
in Python and compiled, beside the plain sqp MPC in the same run.
``--predictors``: only the sqp MPC with every predictor, in the file's sea, a wind sea with
a swell and a sea going from Hs 2 to 3.5 m over the run (benchmarks/_predictors.py);
targets with the best predictor: efficiency >= 98.5 % in the file's sea, >= 98 % in the
bimodal one, and in the changing sea no worse than the AR reference.
Writes <out-dir>/mpc_aframe.{md,json} (``--quick``: 60 s, *_quick.*; ``--realtime``: only the
sqp's rows and the real-time table, *_realtime.*; ``--predictors``: *_predictors.*).
"""
import sys
import time
from pathlib import Path

from offshore_ocp.devices.aframe import codegen as aframe_codegen
from offshore_ocp.devices.aframe import simulate as aframe_simulate
from offshore_ocp.io.config import load_config

from ._closed_loop import NOTES, SOLVER_HEADER, solve_time_note, solver_cell, solver_cells, solver_fields, write_results
from ._predictors import PREDICTORS, best, predictors_option, run_predictors, study_lines, table, with_sea
from ._realtime import cases, device_run, realtime_option, run_cases, section, suffix
from .harness import arguments, environment, header_lines, load_average

ROOT = Path(__file__).resolve().parent.parent
PROBLEM = ROOT / "problems/aframe_mpc.yaml"
TARGETS = {"efficiency": 0.95, "median_ms": 10.0, "p99_ms": 30.0}
# the real-time iteration's feedback phase (the latency from measurement to command)
RT_TARGETS = {"compiled": (0.5, 2.0), "python": (1.0, 3.0), "within": 0.002}   # 0.2 points
CASES = [("pid", None, None), ("open-loop", "sqp", None)] + [("mpc", "sqp", p) for p in PREDICTORS] + [
    ("mpc", solver, predictor) for predictor in ("autoregressive", "perfect") for solver in ("fatrop", "ipopt")]
# the predictor study's seas beside the file's: (name, sea_state keys, efficiency target)
SEAS = [("bimodal: wind sea Hs 2 m, Tp 7 s + swell Hs 1.5 m, Tp 14 s",
         {"hs": 2.0, "tp": 7.0, "swell": {"hs": 1.5, "tp": 14.0}}, 0.98),
        ("changing: Hs 2 -> 3.5 m over 600 s, Tp 9 s", {"hs": 2.0, "change": {"hs": 3.5, "duration_s": 600.0}},
         "autoregressive")]
PREDICTOR_TARGET = 0.985


def options(ap):
    realtime_option(ap)
    predictors_option(ap)


def main():
    args, command = arguments("mpc_aframe.py", __doc__, "60 s instead of 10 minutes", extra=options)
    cfg = load_config(PROBLEM)
    if args.quick:
        cfg = cfg.model_copy(update={"closed_loop": cfg.closed_loop.model_copy(update={"duration_s": 60.0})})
    if args.predictors:
        return predictor_study(args, command, cfg)
    sc = aframe_simulate.scenario(cfg)
    mru = aframe_simulate.mru_record(cfg, sc)
    load0, start = load_average(), time.perf_counter()
    rows = []
    for controller, solver, predictor in cases(CASES, args):
        _, s = aframe_simulate.simulate(cfg, controller, solver, predictor, mru=mru)
        row = {"controller": controller, "solver": solver, "predictor": predictor,
               **{k: s[k] for k in ("efficiency", "load_heave_std_m", "pulley_heave_std_m",
                                    "load_heave_max_m", "peak_rope_speed_m_s",
                                    "peak_rope_acceleration_m_s2", "limits_violated",
                                    "min_rope_tension_kN", "wall_time_s")}}
        row.update(solver_fields(s))
        rows.append(row)
        print(f"{controller} {solver or ''} {predictor or ''}: efficiency {100 * row['efficiency']:.2f} %"
              + solve_time_note(row),
              file=sys.stderr, flush=True)
    run = device_run(cfg, aframe_simulate.simulate, mru=mru)
    rt_rows = run_cases(run, lambda qp: aframe_codegen.controller(cfg, qp),
                        lambda s: s["efficiency"], cfg.closed_loop.duration_s,
                        lambda line: print(line, file=sys.stderr, flush=True))
    total = time.perf_counter() - start
    env = environment(command, load0, load_average())
    out = write_results(args.out_dir, "mpc_aframe" + suffix(args), env,
                        str(PROBLEM.relative_to(ROOT)), cfg, TARGETS, rows + rt_rows)
    c = cfg.closed_loop
    lines = [f"# Closed-loop heave compensation, A-frame on the supply vessel's stern "
             f"({c.duration_s:g} s, {1 / c.period_s:g} Hz)", ""]
    lines += header_lines(env, total) + ["",
        f"Sea Hs 2.5 m, Tp 9 s, head seas (seed {cfg.vessel.sea_state.seed}); plant rope stiffness "
        f"x{c.plant.rope_stiffness_factor:g}, load mass x{c.plant.load_mass_factor:g}; measurement delay "
        f"{c.delay_s:g} s; MRU noise {c.mru_noise.position_m:g} m / {c.mru_noise.velocity_m_s:g} m/s / "
        f"{c.mru_noise.acceleration_m_s2:g} m/s^2; MPC horizon {c.mpc.horizon_s:g} s, "
        f"{c.mpc.steps_per_interval} RK4 steps per interval; efficiency over t >= {c.settle_s:g} s.", "",
        "| controller | solver (Hessian) | predictor | efficiency | load heave std [cm] | peak rope speed [m/s] | "
        "peak rope acc. [m/s^2] | limits | " + SOLVER_HEADER,
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        eff_ok = "" if r["controller"] != "mpc" or r["predictor"] != "autoregressive" else (
            " (met)" if r["efficiency"] >= TARGETS["efficiency"] else " (MISSED)")
        solver = solver_cell(r)
        lines.append(
            f"| {r['controller']} | {solver} | {r['predictor'] or '-'} | "
            f"{100 * r['efficiency']:.2f} %{eff_ok} | {100 * r['load_heave_std_m']:.2f} | "
            f"{r['peak_rope_speed_m_s']:.2f} | {r['peak_rope_acceleration_m_s2']:.2f} | "
            f"{'VIOLATED' if r['limits_violated'] else 'kept'} | "
            + solver_cells(r, TARGETS))
    lines += [""] + NOTES + [""] + realtime_lines(rows, rt_rows, cfg)
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print(f"wrote {out}.md/.json ({total:.0f} s)", file=sys.stderr)


def predictor_study(args, command, cfg):
    seas = [("the file's: Hs 2.5 m, Tp 9 s", cfg, PREDICTOR_TARGET)] + [
        (name, with_sea(cfg, changes), target) for name, changes, target in SEAS]
    load0, start = load_average(), time.perf_counter()

    def record_of(c):
        return {"mru": aframe_simulate.mru_record(c, aframe_simulate.scenario(c))}

    def figures(s):
        return {"efficiency": s["efficiency"], "load_heave_std_m": s["load_heave_std_m"],
                "pulley_heave_std_m": s["pulley_heave_std_m"]}
    rows = run_predictors([(name, c) for name, c, _ in seas], aframe_simulate.simulate, record_of, figures)
    total = time.perf_counter() - start
    env = environment(command, load0, load_average())
    targets = {name: target for name, _, target in seas}
    out = write_results(args.out_dir, "mpc_aframe_predictors" + ("_quick" if args.quick else ""), env,
                        str(PROBLEM.relative_to(ROOT)), cfg, targets, rows)
    n = cfg.closed_loop.mru_noise
    lines = study_lines("Closed-loop heave compensation with every motion predictor, A-frame", env, total, cfg,
                        f"{n.position_m:g} m / {n.velocity_m_s:g} m/s / {n.acceleration_m_s2:g} m/s^2",
                        f"head seas (seed {cfg.vessel.sea_state.seed})", "efficiency")
    lines += table(rows, "efficiency | load heave std [cm] | pulley heave std [cm]",
                   lambda r: f"{100 * r['efficiency']:.2f} % | {100 * r['load_heave_std_m']:.2f} | "
                             f"{100 * r['pulley_heave_std_m']:.1f}")
    lines += ["", "Targets, with the best predictor of each sea:", ""]
    for name, _, target in seas:
        b = best(rows, name, "efficiency", True)
        if target == "autoregressive":
            ar = next(r for r in rows if r["sea"] == name and r["predictor"] == "autoregressive")
            ok, want = b["efficiency"] >= ar["efficiency"], f"no worse than AR's {100 * ar['efficiency']:.2f} %"
        else:
            ok, want = b["efficiency"] >= target, f">= {100 * target:g} %"
        lines.append(f"- {name}: {b['predictor']} {100 * b['efficiency']:.2f} % ({want}: "
                     f"{'met' if ok else 'MISSED'})")
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print(f"wrote {out}.md/.json ({total:.0f} s)", file=sys.stderr)


def _efficiency(value, signed=False):
    return f"{100 * value:+.2f} points" if signed else f"{100 * value:.2f} %"


def realtime_lines(rows, rt_rows, cfg):
    sqp = {(r["predictor"], round(cfg.closed_loop.duration_s)): r["efficiency"] for r in rows
           if r["controller"] == "mpc" and r["solver"] == "sqp"}
    return section(rt_rows, sqp, "efficiency", _efficiency, RT_TARGETS)


if __name__ == "__main__":
    main()
