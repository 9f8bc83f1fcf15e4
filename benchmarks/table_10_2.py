"""Benchmark: Table 10.2 -- quasi-static IK, Fourier initial approximations, Nelder-Mead.

    python -m benchmarks.table_10_2 [--quick] [--out-dir DIR]

The jib crane with the auxiliary system (offshore_ocp.devices.jib_crane.model, reference data
of section 10.3.3) on the deck motion (10.57), for stabilisation times 20 s and 60 s
(400 / 1200 shooting intervals of 0.05 s, 2 RK4 steps each):

1. idle drives: goal (10.59);
2. quasi-static inverse kinematics (10.53)-(10.56) on a 0.025 s grid, splined and
   simulated on the dynamic model as per-interval piecewise-constant accelerations;
3. Fourier analysis (10.67)-(10.71) of the IK drives over one period T = 2 pi / 0.52 s
   (N = 512 samples) with n = 2, 4, 6 harmonics per drive -> pseudo-harmonic drives
   (10.60), the initial approximations; their goal;
4. Nelder-Mead (scipy, single shooting) from each initial approximation within the
   bounds (10.66) of ``harmonic_box``; goal, iterations, evaluations, time.

Start state: the model's, the load at r_L0 moving with the rope's end D with the rope
neither stretching nor slackening (v_L = v_D + r_B alpha' e). For comparison the IK drive
and the initial approximations are also simulated from the start "load moving with D"
(v_L = v_D, the rope paid out at t = 0 ignored), built here for that purpose only.

Evaluation caps: 250 x decisions for 20 s, 150 x decisions for 60 s (a 60 s evaluation
costs three 20 s ones), about 10 minutes in all on 2 cores; a run stopped by its cap says
so. ``--quick``: n = 2 and 4 only, cap 150 evaluations, writes ``table_10_2_quick.*``.
Writes ``<out-dir>/table_10_2.md`` and ``.json``. Progress bar on stderr only when it is a terminal.
"""
import json
import sys
import time
from pathlib import Path

import casadi
import numpy as np
from tqdm import tqdm

from offshore_ocp import Ocp
from offshore_ocp.devices.jib_crane.ik import DRIVE_ANGLES, IkDriveFunctions
from offshore_ocp.devices.jib_crane.ik_fourier import fourier_fits, set_harmonic_drive_functions
from offshore_ocp.devices.jib_crane.model import JibCraneParameters, jib_crane_model, point_D
from offshore_ocp.drive_functions.fourier import evaluate_series
from offshore_ocp.io.config import load_config
from offshore_ocp.motion.vessel import vessel_motion as motion_of_file

from .harness import arguments, environment, header_lines, load_average

HORIZONS = (20.0, 60.0)
HARMONICS = (2, 4, 6)
QUICK_HARMONICS = (2, 4)
INTERVAL = 0.05            # shooting interval, s
STEPS = 2                  # RK4 steps per interval
IK_DT = 0.025              # IK sample spacing (10.53), s
FOURIER_SAMPLES = 512      # N of (10.68)-(10.70)
OMEGA = 0.52               # base frequency of (10.57), rad/s
CAP_PER_DECISION = {20.0: 250, 60.0: 150}
QUICK_CAP = 150
BOX = dict(amplitude_factor=2.0, amplitude_margin=0.01, frequency_fraction=0.1, phase_range=np.pi / 2)

DOCUMENT = {
    "idle": {20.0: 47.07, 60.0: 142.10},
    20.0: {2: (0.579625, 0.388667, 3053, 6.5), 4: (0.000571, 0.000208, 3835, 9.0),
           6: (0.000054, 0.000011, 10894, 33.0)},
    60.0: {2: (1.677738, 1.226042, 1699, 13.0), 4: (0.001667, 0.000555, 3673, 27.0),
           6: (0.000121, 0.000490, 10369, 85.0)},
}


def vessel_motion():
    """Deck motion (10.57) as the reference problem file gives it (angles in degrees there)."""
    return motion_of_file(load_config(Path(__file__).resolve().parent.parent / "problems/jib_crane_aux.yaml"))


def start_moving_with_D(model, params, motion):
    """A copy of the model whose start ignores the drum's pay-out: v_L(0) = v_D(0)."""
    import copy
    t = casadi.SX.sym("t")
    x0 = casadi.SX.sym("x0", model.nx)
    ix = model.x.index
    theta, gamma = x0[ix("theta")], x0[ix("gamma")]
    r_D = point_D(params, motion, t, theta, gamma)
    v_D = (casadi.jacobian(r_D, t) + casadi.jacobian(r_D, theta) * x0[ix("theta_rate")]
           + casadi.jacobian(r_D, gamma) * x0[ix("gamma_rate")])
    v_D = casadi.substitute(v_D, t, 0.0)
    names = ("load_vx", "load_vy", "load_vz")
    out = [x0[i] for i in range(model.nx)]
    for k, n in enumerate(names):
        out[ix(n)] = v_D[k]
    new = copy.copy(model)
    new.complete_initial = (casadi.Function("complete_with_D", [x0], [casadi.vertcat(*out)]), names)
    return new


def make_ocp(model, horizon, steps=STEPS):
    ocp = Ocp(model, horizon=horizon, intervals=int(round(horizon / INTERVAL)), steps_per_interval=steps)
    ocp.minimize_integral(ocp.y["goal_integrand"])
    return ocp


def deviation(result, r_L0):
    return {c: float(np.abs(result.y[f"load_{c}"] - r_L0[i]).max()) for i, c in enumerate("xyz")}


# ---- the parts of the table ---------------------------------------------------------------
def idle_rows(models):
    rows = {}
    for T in HORIZONS:
        t0 = time.perf_counter()
        r = make_ocp(models["model"], T).simulate()
        rows[T] = {"goal": r.objective, "document": DOCUMENT["idle"][T],
                   "max_deviation_m": deviation(r, models["r_L0"]), "time_s": time.perf_counter() - t0}
    return rows


def ik_rows(params, motion, models):
    rows = {}
    for T in HORIZONS:
        t0 = time.perf_counter()
        ik = IkDriveFunctions.solve(params, motion, T, dt=IK_DT)
        ik_time = time.perf_counter() - t0
        s = ik.samples
        row = dict(ik.summary(), ik_time_s=ik_time,
                   newton_iterations_mean=float(s["newton_iterations"].mean()),
                   tension_range_N=[float(s["tension"].min()), float(s["tension"].max())],
                   ranges_rad={n: [float(s[n].min()), float(s[n].max())] for n in DRIVE_ANGLES},
                   spline_rate_error={n: float(np.abs(ik.rate(n, s["t"]) - s[r]).max())
                                      for n, r in zip(DRIVE_ANGLES, ("drum_speed", "theta_rate", "gamma_rate"))})
        for key in ("model", "with_D"):
            ocp = make_ocp(models[key], T)
            r = ik.simulate(ocp)
            row[f"goal_{key}_start"] = r.objective
            row[f"max_deviation_{key}_start_m"] = deviation(r, models["r_L0"])
        # the piecewise-constant drive's own error: the same IK drive on a grid twice as fine
        fine = Ocp(models["model"], horizon=T, intervals=int(round(2 * T / INTERVAL)), steps_per_interval=STEPS)
        fine.minimize_integral(fine.y["goal_integrand"])
        row["goal_model_start_half_interval"] = ik.simulate(fine).objective
        rows[T] = row
    return rows


def fourier_rows(params, motion, harmonics):
    fits, rows = {}, {}
    t_check = np.linspace(0.0, 2 * np.pi / OMEGA, 1001)
    for n in harmonics:
        t0 = time.perf_counter()
        fits[n] = fourier_fits(params, motion, n, samples=FOURIER_SAMPLES, omega=OMEGA)
        dt = time.perf_counter() - t0
        ik = IkDriveFunctions.solve(params, motion, 2 * np.pi / OMEGA, dt=(2 * np.pi / OMEGA) / 1000)
        err = {}
        for name in DRIVE_ANGLES:
            f = fits[n][name]
            approx = evaluate_series(f["x0"], f["amplitudes"], f["phases"], OMEGA, t_check)
            err[name] = float(np.abs(approx - ik.angle(name, t_check)).max())
        rows[n] = {"fit_time_s": dt, "max_error_rad": err,
                   "coefficients": {name: {"x0": fits[n][name]["x0"],
                                           "amplitudes": fits[n][name]["amplitudes"].tolist(),
                                           "phases": fits[n][name]["phases"].tolist()} for name in DRIVE_ANGLES}}
    return fits, rows


def initial_goals(models, fits, T, n, steps=STEPS, drag=None, keys=("model", "with_D")):
    """Goal of the Fourier initial approximation with n harmonics, by start state."""
    out = {}
    for key in keys:
        ocp = make_ocp(models[key], T, steps)
        if drag is not None:
            ocp.param_values[ocp.p.index("drag")] = drag
        theta0 = set_harmonic_drive_functions(ocp, fits[n], bounds="box", **BOX)
        out[key] = ocp.simulate(theta0).objective
    return out


def nm_run(models, fits, T, n, cap, bar):
    ocp = make_ocp(models["model"], T)
    theta0 = set_harmonic_drive_functions(ocp, fits[n], bounds="box", **BOX)
    initial = ocp.simulate(theta0)
    t0 = time.perf_counter()
    res = ocp.solve("nelder-mead", max_evaluations=cap, initial_guess=theta0,
                    progress=bar if not bar.disable else None)
    wall = time.perf_counter() - t0
    # the optimum checked on a step half as long (is NM fitting integration error?)
    check = make_ocp(models["model"], T, steps=2 * STEPS)
    set_harmonic_drive_functions(check, fits[n], bounds="box", **BOX)
    finer = check.simulate(res.theta).objective
    lo = np.concatenate([par.bounds()[0] for _, par, _ in ocp.decision_layout()])
    hi = np.concatenate([par.bounds()[1] for _, par, _ in ocp.decision_layout()])
    at_bound = int(np.sum((res.theta <= lo + 1e-12 * (1 + np.abs(lo))) | (res.theta >= hi - 1e-12 * (1 + np.abs(hi)))))
    stats = {k: v for k, v in res.stats.items() if k != "options"}
    return {"horizon_s": T, "harmonics": n, "decisions": int(theta0.size), "cap": int(cap),
            "initial_goal": initial.objective, "optimised_goal": res.objective,
            "optimised_goal_half_step": finer, "improvement_factor": initial.objective / res.objective,
            "decisions_at_bound": at_bound, "wall_time_s": wall, "stats": stats,
            "document": dict(zip(("initial", "optimised", "iterations", "time_min"), DOCUMENT[T][n])),
            "theta0": theta0.tolist(), "theta_opt": res.theta.tolist(),
            "max_deviation_m": deviation(res, models["r_L0"])}


# ---- report ---------------------------------------------------------------------------------
def g(v, digits=4):
    return f"{v:.{digits}g}"


def f6(v):
    """Six decimals as the document prints them, or scientific where that would hide the value."""
    return f"{v:.6f}" if abs(v) >= 1e-4 else f"{v:.3e}"


def status_text(run):
    st = run["stats"]
    return "cap hit" if st["status"] == "evaluation_cap_reached" else st["status"]


def differences(data):
    """The paragraph on where and why the numbers differ, from the numbers themselves."""
    idle, ik, sens, init = data["idle"], data["ik"], data["sensitivity"], data["initial"]
    drag = sens["drag"]
    parts = [
        f"**Idle drives.** {g(idle[20.0]['goal'])} / {g(idle[60.0]['goal'])} against the document's 47.07 / 142.10 "
        f"({100 * (idle[20.0]['goal'] / 47.07 - 1):+.1f} % / {100 * (idle[60.0]['goal'] / 142.10 - 1):+.2f} %). "
        "The idle goal is the load's pendulum swing, set by the horizontal damping: the document does not give its "
        "hydrodynamic forces F and T, and the model's linear drag of 1.6e4 N s/m (our assumption) is what brings "
        f"the idle goal there -- with no drag it is {g(drag[0.0]['idle'][20.0])} / {g(drag[0.0]['idle'][60.0])}, "
        f"with half the drag {g(drag[8000.0]['idle'][20.0])} / {g(drag[8000.0]['idle'][60.0])}, with twice "
        f"{g(drag[32000.0]['idle'][20.0])} / {g(drag[32000.0]['idle'][60.0])}.",
        "**Geometry.** Jib 14 m at 50 deg on a pedestal 1.025 m high, L_D = 5 m: G is "
        f"{data['geometry']['G_to_load_m']:.3f} m above the load at rest (the document: 31.75 m). The frame "
        "reading of (10.50)-(10.52) (jib transform, deck rotation order) is the model's and is not varied here.",
        "**Start state.** The document does not say how the load moves at t = 0. The model starts it at r_L0 "
        "moving with the rope's end D with the rope neither stretching nor slackening. The quasi-static drives "
        f"start with the drum turning at {ik[20.0]['initial_drum_speed']:.3g} rad/s; had the load simply moved with "
        "D (the rope's pay-out ignored) it would start with a spurious axial transient "
        f"(max |z_L - z_L0| {ik[20.0]['max_deviation_with_D_start_m']['z']:.3g} m) that alone gives a goal of "
        f"{g(ik[20.0]['goal_with_D_start'])} / {g(ik[60.0]['goal_with_D_start'])} for the IK drive (against "
        f"{g(ik[20.0]['goal_model_start'])} / {g(ik[60.0]['goal_model_start'])}) and puts a floor under the "
        "initial approximations (column 'initial, load moving with D'); the document's n = 4 and 6 values "
        "are below that floor, so its start cannot have had such a transient.",
        f"**IK drive on the dynamic model.** Its goal, {g(ik[20.0]['goal_model_start'])} / "
        f"{g(ik[60.0]['goal_model_start'])}, is the piecewise-constant acceleration's error: on intervals half as long "
        f"it falls to {g(ik[20.0]['goal_model_start_half_interval'])} / "
        f"{g(ik[60.0]['goal_model_start_half_interval'])}. "
        "The quasi-static solution holds the load exactly at r_L0 in the dynamic model too (no velocity, so no "
        "drag; no acceleration, so no inertia) except for the rope damping's response to the slowly changing "
        "static stretch, so it is nearly the exact optimum. The document does not report its goal.",
    ]
    n2, n4, n6 = (init.get(n) for n in HARMONICS)
    txt = (f"**Initial approximations.** n = 2: {g(n2['goal'][20.0]['model'])} / {g(n2['goal'][60.0]['model'])} "
           f"against 0.579625 / 1.677738 ({100 * (n2['goal'][20.0]['model'] / 0.579625 - 1):+.1f} % / "
           f"{100 * (n2['goal'][60.0]['model'] / 1.677738 - 1):+.1f} %): with two harmonics the residual is the "
           "harmonics the fit leaves out (drum error up to "
           f"{n2['max_error_rad']['drum_angle']:.2g} rad), which the crane's kinematics and the deck motion fix; "
           "that part agrees.")
    if n4 and n6:
        txt += (f" n = 4: {g(n4['goal'][20.0]['model'])} / {g(n4['goal'][60.0]['model'])} against 0.000571 / 0.001667 "
                f"(ours {n4['goal'][20.0]['model'] / 0.000571:.2g}x / {n4['goal'][60.0]['model'] / 0.001667:.2g}x the "
                f"document's); n = 6: {g(n6['goal'][20.0]['model'])} / {g(n6['goal'][60.0]['model'])} against "
                f"0.000054 / 0.000121 (ours {n6['goal'][20.0]['model'] / 0.000054:.2g}x / "
                f"{n6['goal'][60.0]['model'] / 0.000121:.2g}x). At these levels the goal is set by the 4th-6th "
                "harmonics of the drives (amplitudes 1e-3 .. 1e-4 rad, below), i.e. by the kinematics in detail "
                "(our frame reading), by the dynamic model's fine print (rope damping, the drag's form) and by "
                "how the fit was sampled, none of which the document specifies; drag alone does not reconcile "
                f"them: from half to twice our drag the n = 4 goal (20 s) only goes from "
                f"{g(drag[8000.0]['initial'][4][20.0])} to {g(drag[32000.0]['initial'][4][20.0])} while the idle "
                "goal moves away from the document's.")
    parts.append(txt)
    st = sens["steps"]
    parts.append(
        "**Simulator step.** RK4, 0.025 s steps (0.05 s intervals, 2 steps). Halving the step changes the idle goal "
        f"by {abs(st['idle'][20.0][1] / st['idle'][20.0][0] - 1):.1e} and the initial approximations by at most "
        f"{max(abs(st['initial'][n][T][1] / st['initial'][n][T][0] - 1) for n in st['initial'] for T in HORIZONS):.1e} "
        "(relative); every optimised drive is re-simulated with half the step (last column), so the optimised "
        "values are not integration error Nelder-Mead learned to exploit.")
    runs = sorted(data["nelder_mead"], key=lambda r: (r["horizon_s"], r["harmonics"]))
    nm = "; ".join(f"{int(r['horizon_s'])} s, n = {r['harmonics']}: x{r['improvement_factor']:.3g} in "
                   f"{r['stats']['iterations']} iterations / {r['stats']['evaluations']} evaluations "
                   f"({status_text(r)})" for r in runs)
    ours = [r["improvement_factor"] for r in runs]
    theirs = [DOCUMENT[T][n][0] / DOCUMENT[T][n][1] for T in HORIZONS for n in HARMONICS]
    doc = ", ".join(f"{int(T)} s n = {n}: x{DOCUMENT[T][n][0] / DOCUMENT[T][n][1]:.3g}"
                    for T in HORIZONS for n in HARMONICS)
    gain = [data["idle"][r["horizon_s"]]["goal"] / r["initial_goal"] for r in runs]
    capped = sum(r["stats"]["status"] == "evaluation_cap_reached" for r in runs)
    at_bound = sum(r["decisions_at_bound"] for r in runs)
    prep = max([data["ik"][T]["ik_time_s"] for T in HORIZONS] + [r["fit_time_s"] for r in init.values()])
    below = sum(r["optimised_goal"] < DOCUMENT[r["horizon_s"]][r["harmonics"]][1] for r in runs)
    parts.append(
        "**Nelder-Mead.** scipy's Nelder-Mead (adaptive coefficients, the dimension being above 6) on all 1 + 3n "
        "parameters of each drive, inside the bounds (10.66): amplitudes in [0, 2 A + 0.01 A_max] (a harmonic "
        "may double or nearly vanish; a negative amplitude would only duplicate a phase shift of pi), "
        "frequencies within +-10 % but never more than 0.45 omega away (neighbouring harmonics keep their "
        "identity; the deck motion is exactly periodic, so v omega are the natural values and only the finite "
        "horizon rewards a shift), phases within +-pi/2, the constant term within +-(0.01 A_max + 0.1 sum A); "
        f"{at_bound} optimised parameters in all ended on a bound ('at a bound' column). Initial simplex: "
        "HarmonicDrive's steps (amplitudes "
        "1 % of the drive's largest, frequencies 5 %, phases 0.5 rad); simplex steps scaled to each fitted "
        "harmonic (a few % of its amplitude and phase) did worse in a separate trial with equal caps (20 s, not rerun "
        "here). Evaluations are "
        f"capped for the time budget; {capped} of {len(runs)} runs stopped on their cap, i.e. were still "
        f"improving: {nm}. The document's factors: {doc} (it does not say whether its 'iterations' count "
        "simplex iterations or goal evaluations; its 60 s, n = 6 row gets worse, 0.000121 -> 0.000490, which a "
        "simplex that keeps its best vertex cannot do, probably a misprint). Our optimisation improves the "
        f"initial approximations by x{min(ours):.3g} .. x{max(ours):.3g} (the document: "
        f"x{min(t for t in theirs if t > 1):.3g} .. x{max(theirs):.3g}) and ends below the document's optimised "
        f"goal in {below} of {len(runs)} rows -- the document gives no NM settings (stopping rule, simplex, "
        "bounds), and its runs may have stopped earlier; both agree that this "
        f"is little next to the x{min(gain):.3g} .. x{max(gain):.3g} the initial approximations gain over the "
        f"idle drives, at a cost of minutes of optimisation against at most {prep:.2g} s for the IK or a Fourier fit. "
        f"One 20 s evaluation costs {1e3 * data['seconds_per_evaluation'][20.0]:.1f} ms, one 60 s evaluation "
        f"{1e3 * data['seconds_per_evaluation'][60.0]:.1f} ms (CasADi virtual machine, RK4) on this machine, "
        "shared with other jobs (load average in the header).")
    return "\n\n".join(parts)


def markdown(env, data, total_s):
    out = [
        "# Table 10.2: stabilising the jib crane's load -- IK, Fourier initial approximations, Nelder-Mead",
        "",
        *header_lines(env, total_s),
        "",
        "Model: `offshore_ocp.devices.jib_crane.model` with its reference parameters (jib 14 m at 50 deg, L_D = 5 m, "
        "10 t at z = -20 m, EA 1e8 N, 5 % rope damping, horizontal drag 1.6e4 N s/m), deck motion (10.57), "
        "the model's start state. "
        f"Goal (10.59) by RK4 quadrature, {int(INTERVAL * 1000)} ms intervals with {STEPS} steps "
        f"(20 s: {int(20 / INTERVAL)} intervals, 60 s: {int(60 / INTERVAL)}). IK: Newton per sample, "
        f"{IK_DT} s samples, not-a-knot cubic splines, simulated as per-interval piecewise-constant accelerations. "
        f"Fourier: N = {FOURIER_SAMPLES} IK samples over T = 2 pi / {OMEGA} s. Nelder-Mead caps: "
        + (f"{QUICK_CAP} evaluations (quick run)" if data["quick"] else
           ", ".join(f"{c} x decisions for {int(T)} s" for T, c in CAP_PER_DECISION.items())) + ".",
        "",
        "## Table 10.2 side by side",
        "",
        "| T (s) | n (drum, theta, gamma) | initial goal (ours) | initial (document) | optimised (ours) | "
        "optimised (document) | NM iterations / evaluations (ours) | iterations (document) | NM time (ours) | "
        "time (document) | initial, load moving with D | optimised, half step |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for T in HORIZONS:
        out.append(f"| {int(T)} | idle | {g(data['idle'][T]['goal'])} | {DOCUMENT['idle'][T]:.2f} | | | | | | | "
                   f"{g(data['idle'][T]['goal'])} | {g(data['sensitivity']['steps']['idle'][T][1])} |")
        ikr = data["ik"][T]
        out.append(f"| {int(T)} | quasi-static IK | {g(ikr['goal_model_start'])} | -- | | | | | | | "
                   f"{g(ikr['goal_with_D_start'])} | |")
        for r in data["nelder_mead"]:
            if r["horizon_s"] != T:
                continue
            n, d, st = r["harmonics"], r["document"], r["stats"]
            out.append(
                f"| {int(T)} | {n}, {n}, {n} | {f6(r['initial_goal'])} | {d['initial']:.6f} | "
                f"{f6(r['optimised_goal'])} | {d['optimised']:.6f} | {st['iterations']} / {st['evaluations']} "
                f"({status_text(r)}) | {d['iterations']} | {st['solve_time_s'] / 60:.2f} min | {d['time_min']:g} min | "
                f"{f6(data['initial'][n]['goal'][T]['with_D'])} | {f6(r['optimised_goal_half_step'])} |")
    out += ["", "The same with more digits:", "",
            "| T (s) | n | initial | optimised | improvement | decisions | at a bound | "
            "max abs(r_L - r_L0) x, y, z (m), optimised |",
            "|---|---|---|---|---|---|---|---|"]
    for r in data["nelder_mead"]:
        dv = r["max_deviation_m"]
        out.append(f"| {int(r['horizon_s'])} | {r['harmonics']} | {g(r['initial_goal'])} | {g(r['optimised_goal'])} | "
                   f"x{r['improvement_factor']:.3g} | {r['decisions']} | {r['decisions_at_bound']} | "
                   f"{dv['x']:.2g}, {dv['y']:.2g}, {dv['z']:.2g} |")
    out += ["", "## Quasi-static inverse kinematics (10.53)-(10.56)", "",
            "| T (s) | samples | Newton iterations (max / mean / total) | max residual (m) | IK time (s) | "
            "spline rate error vs exact (rad/s) drum, theta, gamma | goal | goal, load moving with D | "
            "goal, half interval |",
            "|---|---|---|---|---|---|---|---|---|"]
    for T in HORIZONS:
        r = data["ik"][T]
        e = r["spline_rate_error"]
        out.append(f"| {int(T)} | {r['samples']} | {r['newton_iterations_max']} / {r['newton_iterations_mean']:.2f} / "
                   f"{r['newton_iterations_total']} | {r['residual_max_m']:.2g} | {r['ik_time_s']:.2f} | "
                   f"{e['drum_angle']:.1g}, {e['theta']:.1g}, {e['gamma']:.1g} | {g(r['goal_model_start'])} | "
                   f"{g(r['goal_with_D_start'])} | {g(r['goal_model_start_half_interval'])} |")
    rr = data["ik"][60.0]["ranges_rad"]
    out += ["", "Drive ranges over 60 s (rad): " + ", ".join(f"{n} [{v[0]:.3f}, {v[1]:.3f}]" for n, v in rr.items())
            + f"; static rope tension {data['ik'][60.0]['tension_range_N'][0]:.6g} .. "
            f"{data['ik'][60.0]['tension_range_N'][1]:.6g} N; 'exact' rates from the implicit function theorem.",
            "", "## Fourier analysis (10.67)-(10.71) of the IK drives", "",
            "| n | max abs(Fourier - IK) drum (rad) | theta (rad) | gamma (rad) |", "|---|---|---|---|"]
    for n, r in data["initial"].items():
        e = r["max_error_rad"]
        out.append(f"| {n} | {e['drum_angle']:.3g} | {e['theta']:.3g} | {e['gamma']:.3g} |")
    nmax = max(data["initial"])
    c = data["initial"][nmax]["coefficients"]
    out += ["", f"Constant term and amplitudes (rad) of the n = {nmax} fit: " + "; ".join(
        f"{name} {c[name]['x0']:.4g} | "
        "" + ", ".join(f"{a:.3g}" for a in c[name]["amplitudes"]) for name in DRIVE_ANGLES),
        "", "## Sensitivity to the drag (simulations only)", "",
        "| horizontal drag (N s/m) | idle 20 s | idle 60 s | "
        + " | ".join(f"n = {n} 20 s | n = {n} 60 s" for n in data["initial"]) + " |",
        "|---|---|---|" + "---|---|" * len(data["initial"])]
    for d, r in data["sensitivity"]["drag"].items():
        out.append(f"| {d:g} | {g(r['idle'][20.0])} | {g(r['idle'][60.0])} | "
                   + " | ".join(f"{g(r['initial'][n][20.0])} | "
                                f"{g(r['initial'][n][60.0])}" for n in data["initial"]) + " |")
    out += ["", "## Where and why the numbers differ from the document's", "", differences(data), ""]
    return "\n".join(out)


# ---- main -------------------------------------------------------------------------------------
def main(argv=None):
    args, command = arguments("table_10_2.py", __doc__, f"smoke run: n = 2, 4 only, cap {QUICK_CAP}", argv)
    harmonics = QUICK_HARMONICS if args.quick else HARMONICS

    load_start = load_average()
    t_start = time.perf_counter()
    params, motion = JibCraneParameters(), vessel_motion()
    model = jib_crane_model(params, motion)
    models = {"model": model, "with_D": start_moving_with_D(model, params, motion), "r_L0": model.rest.r_L0}
    # at rest D hangs L_D below G on the rope's line, so |G L| = L_D + |D L|
    span = params.element_length + float(np.linalg.norm(model.rest.r_D0 - model.rest.r_L0))
    data = {"quick": bool(args.quick), "geometry": {"G_to_load_m": span,
                         "r_L0": model.rest.r_L0.tolist(), "r_D0": model.rest.r_D0.tolist()}}

    data["idle"] = idle_rows(models)
    data["ik"] = ik_rows(params, motion, models)
    for T in HORIZONS:
        ik = IkDriveFunctions.solve(params, motion, T, dt=IK_DT)
        data["ik"][T]["initial_drum_speed"] = ik.initial_state()["drum_speed"]
    fits, data["initial"] = fourier_rows(params, motion, harmonics)
    for n in harmonics:
        data["initial"][n]["goal"] = {T: initial_goals(models, fits, T, n) for T in HORIZONS}

    sens = {"drag": {}, "steps": {"idle": {}, "initial": {n: {} for n in harmonics}}}
    for drag in (0.0, 8000.0, 16000.0, 32000.0):
        row = {"idle": {}, "initial": {n: {} for n in harmonics}}
        for T in HORIZONS:
            ocp = make_ocp(models["model"], T)
            ocp.param_values[ocp.p.index("drag")] = drag
            row["idle"][T] = ocp.simulate().objective
            for n in harmonics:
                row["initial"][n][T] = initial_goals(models, fits, T, n, drag=drag, keys=("model",))["model"]
        sens["drag"][drag] = row
    for T in HORIZONS:
        sens["steps"]["idle"][T] = [make_ocp(models["model"], T, s).simulate().objective for s in (STEPS, 2 * STEPS)]
        for n in harmonics:
            sens["steps"]["initial"][n][T] = [initial_goals(models, fits, T, n, steps=s, keys=("model",))["model"]
                                              for s in (STEPS, 2 * STEPS)]
    data["sensitivity"] = sens

    plan = []
    for T in HORIZONS:
        for n in harmonics:
            decisions = 3 * (1 + 3 * n)
            plan.append((T, n, QUICK_CAP if args.quick else CAP_PER_DECISION[T] * decisions))
    bar = tqdm(total=sum(p[2] for p in plan), desc="nelder-mead", unit="eval", file=sys.stderr,
               disable=not sys.stderr.isatty())
    data["nelder_mead"] = []
    for T, n, cap in plan:
        bar.set_postfix_str(f"{int(T)} s, n = {n}")
        data["nelder_mead"].append(nm_run(models, fits, T, n, cap, bar))
        if bar.n < sum(p[2] for p in plan[:len(data["nelder_mead"])]) and not bar.disable:
            bar.update(sum(p[2] for p in plan[:len(data["nelder_mead"])]) - bar.n)
    bar.close()
    data["seconds_per_evaluation"] = {}
    for T in HORIZONS:
        runs = [r for r in data["nelder_mead"] if r["horizon_s"] == T]
        data["seconds_per_evaluation"][T] = (sum(r["stats"]["solve_time_s"] for r in runs)
                                             / sum(r["stats"]["evaluations"] for r in runs))
    total = time.perf_counter() - t_start
    env = environment(command, load_start, load_average())
    data["settings"] = {"interval_s": INTERVAL, "steps_per_interval": STEPS, "ik_dt_s": IK_DT,
                        "fourier_samples": FOURIER_SAMPLES, "omega": OMEGA,
                        "box": {k: float(v) for k, v in BOX.items()},
                        "cap_rule": f"quick: {QUICK_CAP:d}" if args.quick else
                        {str(int(T)): f"{c} x decisions" for T, c in CAP_PER_DECISION.items()},
                        "harmonics": list(harmonics), "start": "rope_consistent (model start given alongside)"}

    out_dir = Path(args.out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    stem = "table_10_2_quick" if args.quick else "table_10_2"
    (out_dir / f"{stem}.md").write_text(markdown(env, data, total))
    (out_dir / f"{stem}.json").write_text(json.dumps({"environment": env, "total_runtime_s": total, **jsonable(data)},
                                                     indent=1))
    print(f"wrote {out_dir / stem}.md and .json in {total:.0f} s", file=sys.stderr)
    return data


def jsonable(obj):
    if isinstance(obj, dict):
        return {(str(int(k)) if isinstance(k, float) and k.is_integer() and k in HORIZONS else str(k)): jsonable(v)
                for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, (np.floating, np.integer)):
        return obj.item()
    return obj


if __name__ == "__main__":
    main()
