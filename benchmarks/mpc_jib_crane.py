"""Benchmark: closed-loop load stabilisation of the jib crane with its auxiliary system on
the supply vessel in an irregular sea: MPC (every
solver x predictor), feedforward (quasi-static IK on the measured motion) + PID, the
open-loop drive and the drives idle.

    python -m benchmarks.mpc_jib_crane [--quick] [--realtime | --predictors] [--out-dir DIR]

Sea: Hs 2.5 m, Tp 9 s, bow-quartering (problems/jib_crane_mpc.yaml), 10 minutes at 10 Hz;
plant rope stiffness -20 %, load mass +10 %, every measurement 0.1 s late, MRU noise on
every DOF. The same targets as the A-frame's, applied to the crane: the RMS load error at
most 5 % of the idle one (the 95 % of the A-frame's efficiency), per-step solve median
< 10 ms and 99th percentile < 30 ms, limits never violated. Two extra rows run the MPC and
the PID with a noise-free MRU (how much of the residual error is measurement noise).
Then the real-time table (benchmarks/_realtime.py): the MPC as sqp-rti with each QP solver,
in Python and compiled, beside the plain sqp MPC in the same run.
``--predictors``: only the sqp MPC with every predictor (benchmarks/_predictors.py), then
the learned predictors on the raw MRU record (``mru_filter_s: null``), and a diagnosis: the
best predictor's samples up to the first interval's end with perfect preview after (what the
now-estimate alone costs), and perfect preview with an error of 1 % of each DOF's std,
the same on every row of a step. Target: the ratio to idle <= 0.010 with the best predictor.
Writes <out-dir>/mpc_jib_crane.{md,json} (``--quick``: 60 s, *_quick.*; ``--realtime``: only the
sqp's rows and the real-time table, *_realtime.*; ``--predictors``: *_predictors.*).
"""
import sys
import time
from pathlib import Path

import numpy as np

from offshore_ocp.control.prediction import PerfectPreview, predictor_from_config
from offshore_ocp.devices.jib_crane import codegen as jib_crane_codegen
from offshore_ocp.devices.jib_crane import simulate as jib_crane_simulate
from offshore_ocp.io.config import load_config

from ._closed_loop import NOTES, SOLVER_HEADER, solve_time_note, solver_cell, solver_cells, solver_fields, write_results
from ._predictors import PREDICTORS, best, predictors_option, run_predictors, study_lines, table
from ._realtime import cases, device_run, realtime_option, run_cases, section, suffix
from .harness import arguments, environment, header_lines, load_average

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
    ("mpc", "sqp", p, True) for p in PREDICTORS] + [
    ("mpc", solver, predictor, True) for predictor in ("autoregressive", "perfect") for solver in ("fatrop", "ipopt")
    ] + [("pid", None, None, False), ("mpc", "sqp", "autoregressive", False)]
PREDICTOR_TARGET = 0.010
OFFSET_FRACTION = 0.01        # the diagnosis' error in the now-estimate, of each DOF's std


def options(ap):
    realtime_option(ap)
    predictors_option(ap)


class PerfectWithOffset:
    """Diagnosis: perfect preview with one random offset per step on every DOF's values,
    the same on every row (``fraction`` of each DOF's std; seeded)."""

    name = "perfect + offset"

    def __init__(self, perfect, scale, seed=0):
        self.perfect, self.scale, self.rng = perfect, scale, np.random.default_rng(seed)

    def predict(self, k, n):
        values, rates = self.perfect.predict(k, n)
        return values + self.rng.normal(0.0, 1.0, values.shape[1]) * self.scale, rates


class NowThenPerfect:
    """Diagnosis: a predictor's samples 0 .. ``rows`` - 1 (the now-estimate and the first
    interval's end), the true motion after."""

    name = "now-estimate only"

    def __init__(self, predictor, perfect, rows=2):
        self.predictor, self.perfect, self.rows = predictor, perfect, rows

    def predict(self, k, n):
        values, rates = (np.array(a) for a in self.perfect.predict(k, n))
        v, r = self.predictor.predict(k, n)
        values[:self.rows], rates[:self.rows] = v[:self.rows], r[:self.rows]
        return values, rates


def noise_free(cfg):
    c = cfg.closed_loop
    zero = c.mru_noise.model_copy(update={k: 0.0 for k in type(c.mru_noise).model_fields})
    return cfg.model_copy(update={"closed_loop": c.model_copy(update={"mru_noise": zero})})


def main():
    args, command = arguments("mpc_jib_crane.py", __doc__, "60 s instead of 10 minutes", extra=options)
    cfg = load_config(PROBLEM)
    if args.quick:
        cfg = cfg.model_copy(update={"closed_loop": cfg.closed_loop.model_copy(update={"duration_s": 60.0})})
    if args.predictors:
        return predictor_study(args, command, cfg)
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


def raw_mru(cfg):
    return cfg.model_copy(update={"closed_loop": cfg.closed_loop.model_copy(update={"mru_filter_s": None})})


def predictor_study(args, command, cfg):
    load0, start = load_average(), time.perf_counter()

    def record_of(c):
        return {"rec": jib_crane_simulate.record(c)}

    def figures(s):
        return {"error_ratio_to_idle": s["error_ratio_to_idle"], "rms_load_error_m": s["rms_load_error_m"]}
    fused = f"the file's, MRU values fused with the rates over {cfg.closed_loop.mru_filter_s:g} s"
    rows = run_predictors([(fused, cfg)], jib_crane_simulate.simulate, record_of, figures)
    chosen = best(rows, fused, "error_ratio_to_idle", False)["predictor"]
    raw = raw_mru(cfg)
    rec = jib_crane_simulate.record(raw)
    for predictor in ("multistep", "kalman"):
        _, s = jib_crane_simulate.simulate(raw, "mpc", "sqp", predictor, rec=rec)
        rows.append(_study_row("the file's, raw MRU (mru_filter_s: null)", predictor, s, figures))
    rec = jib_crane_simulate.record(cfg)
    mpc = cfg.closed_loop.mpc

    def now_only(period, exact, measured, offset):
        return NowThenPerfect(predictor_from_config(mpc, period, exact, measured, offset, chosen),
                              PerfectPreview(exact[0], exact[1], offset))
    _, s = jib_crane_simulate.simulate(cfg, "mpc", "sqp", now_only, rec=rec)
    rows.append(_study_row(fused, f"diagnosis: {chosen} to 0.1 s ahead, perfect after", s, figures))
    scale = OFFSET_FRACTION * rec.values[rec.offset:].std(axis=0)

    def offset(period, exact, measured, offset):
        return PerfectWithOffset(PerfectPreview(exact[0], exact[1], offset), scale)
    _, s = jib_crane_simulate.simulate(cfg, "mpc", "sqp", offset, rec=rec)
    rows.append(_study_row(fused, f"diagnosis: perfect + {100 * OFFSET_FRACTION:g} % of std offset", s, figures))
    total = time.perf_counter() - start
    env = environment(command, load0, load_average())
    out = write_results(args.out_dir, "mpc_jib_crane_predictors" + ("_quick" if args.quick else ""), env,
                        str(PROBLEM.relative_to(ROOT)), cfg, {"error_ratio_to_idle": PREDICTOR_TARGET}, rows)
    n, sea = cfg.closed_loop.mru_noise, cfg.vessel.sea_state
    lines = study_lines("Closed-loop load stabilisation with every motion predictor, jib crane", env, total, cfg,
                        f"{n.position_m:g} m, {n.velocity_m_s:g} m/s, {n.angle_rad:g} rad, "
                        f"{n.angle_rate_rad_s:g} rad/s",
                        f"Hs 2.5 m, Tp 9 s, heading {sea.heading_deg:g} deg (seed {sea.seed})", "errors")
    lines += table(rows, "RMS error x / y / z [cm] | ratio to idle",
                   lambda r: " / ".join(f"{100 * r['rms_load_error_m'][a]:.2f}" for a in "xyz")
                   + f" | {r['error_ratio_to_idle']:.4f}")
    b = min((r for r in rows if r["predictor"] in PREDICTORS and r["predictor"] != "perfect"),
            key=lambda r: r["error_ratio_to_idle"])
    ok = b["error_ratio_to_idle"] <= PREDICTOR_TARGET
    lines += ["", f"Target: ratio to idle <= {PREDICTOR_TARGET:g} with the best predictor: {b['predictor']} "
              f"({b['sea']}) {b['error_ratio_to_idle']:.4f}, {'met' if ok else 'MISSED'}."]
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print(f"wrote {out}.md/.json ({total:.0f} s)", file=sys.stderr)


def _study_row(sea, predictor, s, figures):
    row = {"sea": sea, "predictor": predictor, **figures(s), "prediction_time_ms": s["prediction_time_ms"],
           "solve_time_ms": s["solve_time_ms"], "failed_solves": s["failed_solves"],
           "limits_violated": s["limits_violated"]}
    print(f"{sea}, {predictor}: ratio to idle {row['error_ratio_to_idle']:.4f}", file=sys.stderr, flush=True)
    return row


def _ratio(value, signed=False):
    return f"{value:+.4f}" if signed else f"{value:.4f}"


if __name__ == "__main__":
    main()
