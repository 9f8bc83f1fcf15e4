"""Benchmark: the neural-network surrogate of the pipe force on the reel (book section 10.4.1).

    python -m benchmarks.reel_surrogate [--quick] [--out-dir DIR]

1. Training data: closed-loop runs (50 s, 50 Hz) of the lumped-mass model
   (``ReelLay(n_segments=10, reel=ReelProperties(ramp_s=10.0))``) for A = 1, 2, 3, 4 deg x
   T = 6, 8, 10, 12 s, modes passive / active / velocity, the active and velocity
   controllers with four controller-knowledge variants (the passive brake has none).
2. Training of the MLP (offshore_ocp/devices/reel_lay/surrogate.py) on every 10th sample.
3. Held-out cases, never used for training or for any design choice: (A, T) = (1.5 deg,
   11 s), (2.5 deg, 9 s), (3.5 deg, 7 s), each mode, nominal controller: RMS and max error
   of the tension [kN] with the features of the lumped run (open loop).
4. Speed: MLP per sample (numpy, CasADi), 50 s closed-loop run of the surrogate reel model
   against the lumped model's.
5. Closed loop: the surrogate reel model (ReelSurrogate) with the same controllers on the
   held-out cases against the lumped model: tension, reel speed, excess pay-out.

Writes benchmarks/results/reel_surrogate.{md,json} and the weights
offshore_ocp/devices/reel_lay/reel_surrogate.npz (``--quick``: 300 iterations, files ``*_quick.*``,
weights not written).
"""
import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")   # threaded BLAS on this shared 2-core machine:
os.environ.setdefault("OMP_NUM_THREADS", "1")        # training was ~30x slower under load

import statistics
import sys
import time
from functools import partial
from pathlib import Path

import casadi as ca
import numpy as np

from offshore_ocp.devices.reel_lay.loop import ReelLoop
from offshore_ocp.devices.reel_lay.metrics import reel_metrics
from offshore_ocp.devices.reel_lay.reel import ReelLay, ReelProperties
from offshore_ocp.devices.reel_lay.surrogate import (
    KNOWLEDGE_VARIANTS,
    WEIGHTS,
    FeatureSpec,
    ReelSurrogate,
    lumped_runs,
    run_features,
    tension_data,
    train_mlp,
)
from offshore_ocp.io.results import write_json

from .harness import arguments, environment, header_lines, load_average

ROOT = Path(__file__).resolve().parent.parent
AMPLITUDES, PERIODS = (1.0, 2.0, 3.0, 4.0), (6.0, 8.0, 10.0, 12.0)
HELD_OUT = ((1.5, 11.0), (2.5, 9.0), (3.5, 7.0))
MODES = ("passive", "active", "velocity")
HIDDEN, EVERY, SEED, L2 = (32, 32), 10, 0, 1e-6
BAR_KN = 5.0


def log(msg):
    print(msg, file=sys.stderr, flush=True)


def median_time(fn, repeats):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def errors_kN(pred, ref):
    e = (np.asarray(pred) - np.asarray(ref)) / 1e3
    return {"rms_kN": float(np.sqrt(np.mean(e ** 2))), "max_kN": float(np.max(np.abs(e)))}


def speed(lay, mlp, sur, loop, X_run, repeats):
    F = mlp.function()
    Fm = F.map(X_run.shape[0])
    x1 = X_run[100]
    out = {"samples_per_run": int(X_run.shape[0])}
    n = 2000
    out["numpy_single_sample_us"] = median_time(lambda: [mlp.predict(x1) for _ in range(n)], repeats) / n * 1e6
    out["numpy_batch_per_sample_us"] = median_time(lambda: mlp.predict(X_run), repeats) / X_run.shape[0] * 1e6
    out["casadi_single_sample_us"] = median_time(lambda: [F(x1) for _ in range(n)], repeats) / n * 1e6
    Xd = ca.DM(X_run.T)
    out["casadi_map_per_sample_us"] = median_time(lambda: Fm(Xd), repeats) / X_run.shape[0] * 1e6
    case = [HELD_OUT[1]]
    for mode in MODES:
        t0 = time.perf_counter()
        ReelSurrogate(lay, mlp).run(mode, case)                               # fresh: includes the build
        out[f"surrogate_{mode}_first_call_s"] = time.perf_counter() - t0
        out[f"surrogate_{mode}_run_50s_s"] = median_time(partial(sur.run, mode, case), repeats)
        loop.run(mode, case)
        out[f"lumped_{mode}_run_50s_s"] = median_time(partial(loop.run, mode, case), repeats)
        out[f"speedup_{mode}"] = out[f"lumped_{mode}_run_50s_s"] / out[f"surrogate_{mode}_run_50s_s"]
    out["surrogate_rhs_instructions"] = int(sur.casadi_model().rhs.n_instructions())
    out["lumped_rhs_instructions"] = int(loop.model.rhs.n_instructions())
    out["lumped_finer"] = []          # context only: the surrogate was trained on the 10-segment model
    for n_seg in (20, 40):
        fine = ReelLoop(ReelLay(n_segments=n_seg, reel=ReelProperties(ramp_s=10.0)), t_end=50.0)
        fine.run("active", case)
        out["lumped_finer"].append({"n_segments": n_seg, "substeps": fine.substeps,
                                    "rhs_instructions": int(fine.model.rhs.n_instructions()),
                                    "active_run_50s_s": median_time(partial(fine.run, "active", case), repeats)})
    return out


def closed_loop(lay, sur, held, dt):
    rows = []
    for mode in MODES:
        t, ys = sur.run(mode, HELD_OUT)
        for (A, T), y in zip(HELD_OUT, ys):
            ref = held[(mode, A, T)].y
            row = {"mode": mode, "A_deg": A, "T_s": T, "tension": errors_kN(y["top_tension"], ref["top_tension"]),
                   "reel_speed_rms_error_rad_s": float(np.sqrt(np.mean((y["reel_speed"] - ref["reel_speed"]) ** 2))),
                   "excess_payout_max_error_m": float(np.max(np.abs(y["excess_payout"] - ref["excess_payout"]))),
                   "finite": bool(np.all(np.isfinite(y["top_tension"])))}
            m_s, m_l = reel_metrics(y, lay.omega0, dt), reel_metrics(ref, lay.omega0, dt)
            for k in ("delta_U_F_kN", "delta_omega_E_pct", "tension_min_kN", "tension_max_kN"):
                row[k] = {"surrogate": m_s[k], "lumped": m_l[k]}
            rows.append(row)
    _, fine = sur.run("active", [HELD_OUT[2]], substeps=4)        # integration check: RK4 1 vs 4 substeps
    coarse = next(r for r in rows if r["mode"] == "active" and (r["A_deg"], r["T_s"]) == HELD_OUT[2])
    _, ys = sur.run("active", [HELD_OUT[2]])
    coarse["substeps_1_vs_4_tension_max_diff_kN"] = float(np.max(np.abs(ys[0]["top_tension"]
                                                                        - fine[0]["top_tension"]))) / 1e3
    return rows


def markdown(env, total_s, d, stem):
    tr, ho, sp, cl = d["training"], d["held_out"], d["speed"], d["closed_loop"]
    worst = max(r["max_kN"] for r in ho)
    L = ["# Reel: neural-network surrogate of the pipe force on the reel "
         f"(10.4.1){' (quick)' if 'quick' in stem else ''}",
         "", *header_lines(env, total_s), "",
         "## Set-up", "",
         f"- lumped model: `ReelLay(n_segments=10, reel=ReelProperties(ramp_s=10.0))`, T0 = {d['T0_kN']:.1f} kN, "
         "closed loops of `ReelLoop` (50 s, controller period 20 ms), outputs at 50 Hz.",
         f"- training grid: A = {list(AMPLITUDES)} deg x T = {list(PERIODS)} s; modes {', '.join(MODES)}; "
         f"controller knowledge (inertia factor, geometry factor, delay) {d['knowledge_variants']} for active and "
         f"velocity, nominal only for passive: {tr['runs']} runs, every {EVERY}th sample -> {tr['samples']} samples.",
         f"- features ({len(d['features'])}): {', '.join(d['features'])}.",
         f"- MLP: {d['inputs']} inputs -> tanh {' -> tanh '.join(map(str, HIDDEN))} -> 1, plus a linear skip; "
         f"{d['parameters']} parameters; standardised inputs/output, L2 {L2:g}, L-BFGS-B, seed {SEED}, "
         f"{tr['iterations']} iterations in {tr['train_time_s']:.1f} s (data generation {tr['data_time_s']:.1f} s); "
         f"final loss {tr['loss']:.3g}; training-set RMS {tr['train_rms_kN']:.2f} kN, max {tr['train_max_kN']:.1f} kN.",
         "- design choices (filter time constants, size) were made on an internal split of the training grid "
         "((A, T) = (2, 10) and (3, 8) left out), never on the held-out cases below.",
         "", "## Held-out cases (open loop: features from the lumped run)", "",
         "| mode | A [deg] | T [s] | tension swing [kN] | RMS error [kN] | max error [kN] |",
         "| --- | --- | --- | --- | --- | --- |"]
    L += [f"| {r['mode']} | {r['A_deg']:g} | {r['T_s']:g} | {r['swing_kN']:.0f} | {r['rms_kN']:.2f} | "
          f"{r['max_kN']:.1f} |"
          for r in ho]
    L += ["", f"**5 kN bar (held-out max error <= {BAR_KN:g} kN): {'MET' if d['bar_met'] else 'NOT MET'}** -- "
          f"worst held-out max error {worst:.1f} kN, held-out RMS {min(r['rms_kN'] for r in ho):.1f}-"
          f"{max(r['rms_kN'] for r in ho):.1f} kN.", "",
          "## Speed", "",
          f"- MLP per sample: numpy {sp['numpy_single_sample_us']:.1f} us one at a time, "
          f"{sp['numpy_batch_per_sample_us']:.3f} us in a batch of {sp['samples_per_run']} (one 50 s run); "
          f"CasADi Function {sp['casadi_single_sample_us']:.1f} us per call, "
          f"{sp['casadi_map_per_sample_us']:.3f} us mapped over the run.",
          "", "| mode | surrogate 50 s closed loop [s] | lumped 50 s closed loop [s] | speed-up | surrogate first "
              "call (build) [s] |",
          "| --- | --- | --- | --- | --- |"]
    L += [f"| {m} | {sp[f'surrogate_{m}_run_50s_s']:.4f} | {sp[f'lumped_{m}_run_50s_s']:.4f} | "
          f"{sp[f'speedup_{m}']:.1f} | "
          f"{sp[f'surrogate_{m}_first_call_s']:.2f} |" for m in MODES]
    L += ["", "(one held-out case, (2.5 deg, 9 s), median of the repeats; lumped model RK4 with "
          f"{d['lumped_substeps']} substeps per 20 ms, surrogate RK4 with 1.) Right-hand side size: surrogate "
          f"{sp['surrogate_rhs_instructions']} CasADi instructions, lumped 10-segment model "
          f"{sp['lumped_rhs_instructions']}. For context only (the surrogate imitates the 10-segment model): "
          + "; ".join(f"{f['n_segments']} segments: {f['rhs_instructions']} instructions, {f['substeps']} substeps, "
                      f"active 50 s run {f['active_run_50s_s']:.3f} s" for f in sp["lumped_finer"]) + ".", "",
          "## Closed loop: surrogate reel model against the lumped model (held-out cases)", "",
          "Same controllers, same sampling; the surrogate's tension feeds the reel equation.", "",
          "| mode | A [deg] | T [s] | tension RMS / max error [kN] | reel speed RMS error [rad/s] | "
          "excess pay-out max error [m] | delta_U_F surrogate / lumped [kN] | delta_omega_E surrogate / lumped [%] |",
          "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    L += [f"| {r['mode']} | {r['A_deg']:g} | {r['T_s']:g} | {r['tension']['rms_kN']:.1f} / "
          f"{r['tension']['max_kN']:.1f} | "
          f"{r['reel_speed_rms_error_rad_s']:.2e} | {r['excess_payout_max_error_m']:.3f} | "
          f"{r['delta_U_F_kN']['surrogate']:.0f} / {r['delta_U_F_kN']['lumped']:.0f} | "
          f"{r['delta_omega_E_pct']['surrogate']:.0f} / {r['delta_omega_E_pct']['lumped']:.0f} |" for r in cl]
    chk = next(r for r in cl if "substeps_1_vs_4_tension_max_diff_kN" in r)
    L += ["", f"Integration check: RK4 with 1 vs 4 substeps per 20 ms, active, ({chk['A_deg']:g} deg, "
          f"{chk['T_s']:g} s): tension differs by at most {chk['substeps_1_vs_4_tension_max_diff_kN']:.2g} kN.",
          "", "## Reading", "", *d["reading"], "",
          f"Weights: `{d['weights_file']}`" + (" (written by this "
                                               "run)." if d["weights_written"] else " (not written by --quick)."),
          ""]
    return "\n".join(L)


def reading(d):
    ho, cl = d["held_out"], d["closed_loop"]
    by_mode = {m: max(r["max_kN"] for r in ho if r["mode"] == m) for m in MODES}
    cl_mode = {m: max(r["tension"]["max_kN"] for r in cl if r["mode"] == m) for m in MODES}
    verdict = "meets" if d["bar_met"] else "does not meet"
    tr, worst = d["training"], max(ho, key=lambda r: r["max_kN"])
    drift = {m: max(r["excess_payout_max_error_m"] for r in cl if r["mode"] == m) for m in MODES}
    return [
        f"- The surrogate {verdict} the 5 kN bar: held-out max error by mode "
        + ", ".join(f"{m} {v:.1f} kN" for m, v in by_mode.items())
        + f"; worst case {worst['mode']} ({worst['A_deg']:g} deg, {worst['T_s']:g} s).",
        f"- Training-set RMS {tr['train_rms_kN']:.1f} kN, max {tr['train_max_kN']:.0f} kN"
        + (" (already above the bar on the data it was fitted to)" if tr["train_max_kN"] > BAR_KN else "")
        + f"; held-out RMS {min(r['rms_kN'] for r in ho):.1f}-{max(r['rms_kN'] for r in ho):.1f} kN. The lumped "
        "pipeline has lightly damped catenary modes (3.6-17 s, in the wave band), quadratic drag and a stiff axial "
        "path (EA/L about 2.9 MN/m: 1 mm of top motion is about 3 kN), so its top tension depends on internal pipe "
        "state that fixed first-order filters of the top motion only approximate.",
        "- Closed loop, max tension error " + ", ".join(f"{m} {v:.1f} kN" for m, v in cl_mode.items())
        + "; max excess pay-out error " + ", ".join(f"{m} {v:.2f} m" for m, v in drift.items())
        + ". Where the drive holds the reel speed (active, velocity) the error stays near the open-loop one; "
        "the passive reel is free, so a tension error integrates into reel speed and pay-out, which changes "
        "the pipe-top motion the surrogate sees.",
        "- Speed: per 50 s closed-loop run the surrogate reel model runs at "
        + ", ".join(f"{m} {d['speed'][f'speedup_{m}']:.1f}x" for m in MODES)
        + " the speed of the 10-segment lumped model (above 1 = faster): the MLP's right-hand side is "
        f"{d['speed']['surrogate_rhs_instructions']} instructions against the pipeline's "
        f"{d['speed']['lumped_rhs_instructions']}; what it saves is the stiff pipe (1 RK4 substep instead of "
        f"{d['lumped_substeps']}), which pays only against finer pipelines.",
    ]


def main(argv=None):
    args, command = arguments("reel_surrogate.py", __doc__,
                              "300 iterations; files *_quick.*; no weights file", argv)
    max_iter, repeats = (300, 2) if args.quick else (8000, 5)
    stem = "reel_surrogate_quick" if args.quick else "reel_surrogate"
    load_start, start = load_average(), time.perf_counter()

    lay = ReelLay(n_segments=10, reel=ReelProperties(ramp_s=10.0))
    spec = FeatureSpec()
    loop = ReelLoop(lay, t_end=50.0)
    dt = loop.dt
    log("training runs of the lumped model ...")
    t0 = time.perf_counter()
    runs = lumped_runs(lay, [(A, T) for A in AMPLITUDES for T in PERIODS], MODES, KNOWLEDGE_VARIANTS, loop=loop)
    X, T = tension_data(lay, runs, spec, every=EVERY)
    data_time = time.perf_counter() - t0
    log(f"training on {X.shape[0]} samples x {X.shape[1]} features ...")
    mlp = train_mlp(X, T, HIDDEN, spec, seed=SEED, max_iter=max_iter, l2=L2, anchor=(np.zeros(X.shape[1]), lay.T0))
    tr = dict(mlp.info, runs=len(runs), data_time_s=data_time, **{
        f"train_{k}": v for k, v in errors_kN(mlp.predict(X), T).items()})
    log(f"  {tr['train_time_s']:.1f} s, {tr['iterations']} iterations, train RMS {tr['train_rms_kN']:.2f} kN")

    log("held-out cases ...")
    held, ho = {}, []
    for mode in MODES:
        for r in loop.run(mode, HELD_OUT):
            held[(mode, r.amplitude_deg, r.period)] = r
            Xh, Th = run_features(lay, r, spec)
            ho.append({"mode": mode, "A_deg": r.amplitude_deg, "T_s": r.period,
                       "swing_kN": float(np.ptp(Th)) / 1e3, **errors_kN(mlp.predict(Xh), Th)})
    for r in ho:
        log(f"  {r['mode']:8s} A {r['A_deg']:g} T {r['T_s']:g}: RMS {r['rms_kN']:.2f} kN, max {r['max_kN']:.1f} kN")

    sur = ReelSurrogate(lay, mlp)
    log("closed loop on the surrogate ...")
    cl = closed_loop(lay, sur, held, dt)
    log("speed ...")
    Xrun, _ = run_features(lay, held[("passive", *HELD_OUT[1])], spec)
    sp = speed(lay, mlp, sur, loop, Xrun, repeats)

    weights_written = not args.quick
    if weights_written:
        WEIGHTS.parent.mkdir(parents=True, exist_ok=True)
        mlp.save(WEIGHTS)
    d = {"T0_kN": lay.T0 / 1e3, "features": list(spec.names), "inputs": mlp.n_inputs,
         "parameters": int(mlp.theta.size), "hidden": list(HIDDEN), "every": EVERY, "seed": SEED, "l2": L2,
         "feature_spec": {"along_taus_s": list(spec.along_taus), "normal_taus_s": list(spec.normal_taus)},
         "knowledge_variants": [tuple(k.describe().values()) for k in KNOWLEDGE_VARIANTS],
         "training_grid": {"amplitudes_deg": AMPLITUDES, "periods_s": PERIODS, "modes": MODES},
         "lumped_substeps": loop.substeps, "training": tr, "held_out_cases": HELD_OUT, "held_out": ho,
         "bar_kN": BAR_KN, "bar_met": bool(max(r["max_kN"] for r in ho) <= BAR_KN),
         "held_out_max_kN": max(r["max_kN"] for r in ho), "speed": sp, "closed_loop": cl,
         "weights_file": str(WEIGHTS.relative_to(ROOT)), "weights_written": weights_written}
    d["reading"] = reading(d)
    total = time.perf_counter() - start
    env = environment(command, load_start, load_average())
    out_dir = Path(args.out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    write_json(out_dir / f"{stem}.json", {"environment": env, "total_runtime_s": total, **d})
    (out_dir / f"{stem}.md").write_text(markdown(env, total, d, stem))
    log(f"wrote {out_dir / stem}.md/.json in {total:.1f} s")


if __name__ == "__main__":
    main()
