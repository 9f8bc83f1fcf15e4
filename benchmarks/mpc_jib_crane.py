"""Benchmark: closed-loop load stabilisation of the jib crane with its auxiliary system on
the supply vessel in an irregular sea (issue 7, the crane after the A-frame): MPC (every
solver x predictor), feedforward (quasi-static IK on the measured motion) + PID, the
open-loop drive and the drives idle.

    python benchmarks/mpc_jib_crane.py [--quick] [--realtime] [--out-dir DIR]

Sea: Hs 2.5 m, Tp 9 s, bow-quartering (problems/jib_crane_mpc.yaml), 10 minutes at 10 Hz;
plant rope stiffness -20 %, load mass +10 %, every measurement 0.1 s late, MRU noise on
every DOF. The same targets as the A-frame's, applied to the crane: the RMS load error at
most 5 % of the idle one (the 95 % of the A-frame's efficiency), per-step solve median
< 10 ms and 99th percentile < 30 ms, limits never violated. Two extra rows run the MPC and
the PID with a noise-free MRU (how much of the residual error is measurement noise).
Then the real-time table (benchmarks/_realtime.py): the MPC as sqp-rti with each QP solver,
in Python and compiled, beside today's sqp in the same run.
Writes <out-dir>/mpc_jib_crane.{md,json} (``--quick``: 60 s, *_quick.*; ``--realtime``: only the
sqp's rows and the real-time table, *_realtime.*).
"""
import sys
import time
from pathlib import Path

from offshore_ocp.devices.jib_crane import codegen as jib_crane_codegen
from offshore_ocp.devices.jib_crane import simulate as jib_crane_simulate
from offshore_ocp.io.config import load_config

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _closed_loop import NOTES, SOLVER_HEADER, solve_time_note, solver_cell, solver_cells, solver_fields, write_results  # noqa: E402
from _environment import arguments, environment, header_lines, load_average  # noqa: E402
from _realtime import cases, device_run, realtime_option, run_cases, section, suffix  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
PROBLEM = ROOT / "problems/jib_crane_mpc.yaml"
TARGETS = {"error_ratio_to_idle": 0.05, "median_ms": 10.0, "p99_ms": 30.0}
# the real-time iteration's feedback phase, compiled; the ratio to idle within 0.002 of the sqp's
RT_TARGETS = {"compiled": (1.0, 3.0), "python": None, "within": 0.002}
# the crane's QPs (3 controls) take daqp 0.2 s and osqp 36 ms each (sqp-rti, 2026-12-17), and
# osqp stalled for seconds in the A-frame's sqp: the sqp's several QPs per step over 120 s
# would take tens of minutes, so those two are left out (sqp-rti with them stays in the table)
SKIPPED = (("sqp", "osqp", "autoregressive", "short"), ("sqp", "daqp", "autoregressive", "short"))
CASES = [("pid", None, None, True), ("open-loop", "sqp", None, True)] + [
    ("mpc", solver, predictor, True) for predictor in ("autoregressive", "perfect")
    for solver in ("sqp", "fatrop", "ipopt")] + [
    ("pid", None, None, False), ("mpc", "sqp", "autoregressive", False)]


def noise_free(cfg):
    c = cfg.closed_loop
    zero = c.mru_noise.model_copy(update={k: 0.0 for k in type(c.mru_noise).model_fields})
    return cfg.model_copy(update={"closed_loop": c.model_copy(update={"mru_noise": zero})})


def main():
    args, command = arguments("mpc_jib_crane.py", __doc__, "60 s instead of 10 minutes", extra=realtime_option)
    cfg = load_config(PROBLEM)
    if args.quick:
        cfg = cfg.model_copy(update={"closed_loop": cfg.closed_loop.model_copy(update={"duration_s": 60.0})})
    records = {True: jib_crane_simulate.record(cfg), False: jib_crane_simulate.record(noise_free(cfg))}
    load0, start = load_average(), time.perf_counter()
    rows = []
    for controller, solver, predictor, noisy in cases(CASES, args):
        run_cfg = cfg if noisy else noise_free(cfg)
        _, s = jib_crane_simulate.simulate(run_cfg, controller, solver, predictor, rec=records[noisy])
        row = {"controller": controller, "solver": solver, "predictor": predictor, "mru_noise": noisy,
               **{k: s[k] for k in ("rms_load_error_m", "error_ratio_to_idle", "max_load_error_m",
                                    "peak_rope_speed_m_s", "limits_violated", "min_rope_tension_kN",
                                    "wall_time_s")},
               "idle_rms_load_error_m": s["idle"]["rms_load_error_m"]}
        row.update(solver_fields(s))
        rows.append(row)
        print(f"{controller} {solver or ''} {predictor or ''}{'' if noisy else ' (no MRU noise)'}: "
              f"ratio to idle {row['error_ratio_to_idle']:.4f}"
              + solve_time_note(row),
              file=sys.stderr, flush=True)
    run = device_run(cfg, jib_crane_simulate.simulate, rec=records[True])
    rt_rows = run_cases(run, lambda qp: jib_crane_codegen.controller(cfg, qp),
                        lambda s: s["error_ratio_to_idle"], cfg.closed_loop.duration_s,
                        lambda line: print(line, file=sys.stderr, flush=True), skip=SKIPPED)
    total = time.perf_counter() - start
    env = environment(command, load0, load_average())
    out = write_results(args.out_dir, "mpc_jib_crane" + suffix(args), env,
                        str(PROBLEM.relative_to(ROOT)), cfg, TARGETS, rows + rt_rows)
    c, sea = cfg.closed_loop, cfg.vessel.sea_state
    idle = rows[0]["idle_rms_load_error_m"]
    lines = [f"# Closed-loop load stabilisation, jib crane with auxiliary system on the supply vessel "
             f"({c.duration_s:g} s, {1 / c.period_s:g} Hz)", ""]
    lines += header_lines(env, total) + ["",
        f"Sea Hs {sea.hs:g} m, Tp {sea.tp:g} s, heading {sea.heading_deg:g} deg (seed {sea.seed}); plant rope "
        f"stiffness x{c.plant.rope_stiffness_factor:g}, load mass x{c.plant.load_mass_factor:g}; measurement "
        f"delay {c.delay_s:g} s; MRU noise {c.mru_noise.position_m:g} m, {c.mru_noise.velocity_m_s:g} m/s, "
        f"{c.mru_noise.angle_rad:g} rad, {c.mru_noise.angle_rate_rad_s:g} rad/s; MPC horizon "
        f"{c.mpc.horizon_s:g} s, {c.mpc.steps_per_interval} RK4 steps per interval; errors over "
        f"t >= {c.settle_s:g} s. Drives idle: RMS load error x / y / z / 3D "
        f"{100 * idle['x']:.2f} / {100 * idle['y']:.2f} / {100 * idle['z']:.2f} / {100 * idle['3d']:.2f} cm.", "",
        "| controller | solver (Hessian) | predictor | MRU noise | RMS error x / y / z [cm] | 3D [cm] | "
        "ratio to idle | limits | min tension [kN] | " + SOLVER_HEADER,
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        e = r["rms_load_error_m"]
        ok = ""
        if r["controller"] == "mpc" and r["predictor"] == "autoregressive" and r["mru_noise"]:
            ok = " (met)" if r["error_ratio_to_idle"] <= TARGETS["error_ratio_to_idle"] else " (MISSED)"
        solver = solver_cell(r)
        lines.append(
            f"| {r['controller']} | {solver} | {r['predictor'] or '-'} | {'yes' if r['mru_noise'] else 'no'} | "
            f"{100 * e['x']:.2f} / {100 * e['y']:.2f} / {100 * e['z']:.2f} | {100 * e['3d']:.2f} | "
            f"{r['error_ratio_to_idle']:.4f}{ok} | {'VIOLATED' if r['limits_violated'] else 'kept'} | "
            f"{r['min_rope_tension_kN']:.1f} | "
            + solver_cells(r, TARGETS))
    sqp = {(r["predictor"], round(c.duration_s)): r["error_ratio_to_idle"] for r in rows
           if r["controller"] == "mpc" and r["solver"] == "sqp" and r["mru_noise"]}
    lines += [""] + NOTES + [""] + section(rt_rows, sqp, "ratio to idle", _ratio, RT_TARGETS)
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print(f"wrote {out}.md/.json ({total:.0f} s)", file=sys.stderr)


def _ratio(value, signed=False):
    return f"{value:+.4f}" if signed else f"{value:.4f}"


if __name__ == "__main__":
    main()
