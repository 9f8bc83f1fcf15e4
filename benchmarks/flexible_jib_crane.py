"""Benchmark: the jib crane's full (flexible-jib) model -- run time against m, and the
verification of the simplified model's drives on it (the document's Figs. 10.20-10.23).

    python -m benchmarks.flexible_jib_crane [--quick] [--out-dir DIR]

1. Drives: problems/jib_crane_aux.yaml solved by IPOPT (multiple shooting on the
   simplified model) over the run's horizon (60 s, the document's observation time),
   and the quasi-static inverse-kinematics drives (10.53)-(10.56), the document's own.
2. Run time of a 60 s full-model run on the optimised drives for m = 2, 4, 8 jib modes
   (median of 3, model build timed apart). Target: under 30 s for m = 4.
3. Replay (m = 4): load x, y, z residual about the start (RMS, peak), the goal (10.59),
   and eta = S / (m_L g) (10.58), drives idle vs controlled, on both models; drive
   errors, jib tip deflection, base reactions (10.46). A figure of x, y, z and eta.
4. Checks: the stiff limit (jib E and drive springs x 1 ... 1000) against the simplified
   model, the time step (5, 2.5, 1.25 ms), the static tip deflection against beam
   theory, the reactions at rest, and the undamped energy balance.

Writes benchmarks/results/flexible_jib_crane.{md,json,png} (``--quick``: 20 s runs,
1 repeat, m = 2 and 4, files ``flexible_jib_crane_quick.*``).
"""
import dataclasses
import statistics
import sys
import time
from pathlib import Path

import numpy as np
import yaml

from offshore_ocp.devices import build_problem
from offshore_ocp.devices.jib_crane.full_model import FlexibleJibCrane
from offshore_ocp.devices.jib_crane.full_model_parameters import DRIVE_NAMES, DriveSpring, FlexibleJibParameters
from offshore_ocp.devices.jib_crane.ik import simulate_ik
from offshore_ocp.devices.jib_crane.model import JibCraneParameters
from offshore_ocp.devices.jib_crane.replay import drive_errors, drive_functions_from_result, residuals
from offshore_ocp.io.config import parse_config
from offshore_ocp.io.results import write_json
from offshore_ocp.motion import VesselMotion
from offshore_ocp.rfem.section import Material

from .harness import arguments, environment, header_lines, load_average, write_markdown

ROOT = Path(__file__).resolve().parent.parent
PROBLEM = ROOT / "problems/jib_crane_aux.yaml"
TARGET_S = 30.0


def log(msg):
    print(msg, file=sys.stderr, flush=True)


def problem(horizon):
    data = yaml.safe_load(PROBLEM.read_text())
    data["horizon_s"] = horizon
    return build_problem(parse_config(data))


def simplified_residuals(result):
    y = result.y
    out = {"load_x": y["load_x"], "load_y": y["load_y"], "load_z": y["load_z"],
           "dynamic_coefficient": y["dynamic_coefficient"]}
    r = residuals(out)
    r["goal"] = goal(result.t, out)
    return r


def goal(t, out):
    """(10.59) about the start, trapezoidal rule."""
    e2 = sum((out[k] - out[k][0])**2 for k in ("load_x", "load_y", "load_z"))
    return float(np.trapezoid(e2, t))


def full_residuals(out):
    r = residuals(out)
    r["goal"] = goal(out["t"], out)
    return r


def deviation_from(out, ref):
    """RMS and peak of |(r - r(0)) - (r_ref - r_ref(0))|, the reference a simplified Result."""
    e = [np.interp(out["t"], ref.t, ref.y[k] - ref.y[k][0]) - (out[k] - out[k][0])
         for k in ("load_x", "load_y", "load_z")]
    d = np.linalg.norm(np.column_stack(e), axis=1)
    return float(np.sqrt(np.mean(d**2))), float(d.max())


def timing(P, motion, drives, horizon, modes, repeats):
    walls, builds, out, crane = [], [], None, None
    for _ in range(repeats):
        t0 = time.perf_counter()
        crane = FlexibleJibCrane(P, FlexibleJibParameters(modes=modes), motion)
        builds.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        out = crane.simulate(drives, horizon)
        walls.append(time.perf_counter() - t0)
    res = full_residuals(out)
    return {"m": modes, "coordinates": crane.n + 6, "steps": out["stats"]["steps"],
            "build_s": statistics.median(builds), "wall_s": statistics.median(walls), "wall_all_s": walls,
            "newton_iterations_per_step": out["stats"]["newton_iterations_per_step"],
            "jacobian_refreshes": out["stats"]["jacobian_refreshes"],
            "jib_frequencies_rad_s": sorted(set(np.round(crane.jib_frequencies, 2).tolist())),
            "static_tip_deflection_m": float(-crane.q_static[2:2 + modes // 2].sum()),
            "residuals": res}


def energy_check(steps):
    P = dataclasses.replace(JibCraneParameters(), rope_damping_ratio=0.0, drag=0.0)
    fp0 = FlexibleJibParameters()
    fp = dataclasses.replace(fp0, material=Material(2.1e11, 8.1e10, 7850.0, 0.0),
                             **{n: DriveSpring(getattr(fp0, n).stiffness, 0.0) for n in DRIVE_NAMES})
    crane = FlexibleJibCrane(P, fp, VesselMotion())
    q, v = crane.q_static.copy(), np.zeros(crane.n)
    iL = crane.i_load.start
    s = crane.static_outputs
    span = s["D_z"] - q[iL + 2]
    q[iL] += 1.0
    q[iL + 2] = s["D_z"] - np.sqrt(span**2 - 1.0) - 0.005
    v[iL + 1] = 0.3
    q[2] += 0.005
    q[4] += 0.003
    E_static = s["kinetic_energy"] + s["potential_energy"] + s["drive_spring_energy"] + s["rope_energy"]
    rows = []
    for h in steps:
        out = crane.simulate(None, 20.0, time_step=h, initial=(q, v), record_every=1)
        E, power, t = out["energy"], out["rope_stiffness_power"], out["t"]
        work = np.concatenate([[0.0], np.cumsum(0.5 * (power[1:] + power[:-1]) * np.diff(t))])
        put_in = E[0] - E_static
        rows.append({"time_step_s": h, "energy_put_in_J": float(put_in),
                     "max_drift_relative": float(np.abs(E - E[0] - work).max() / put_in),
                     "rope_stiffness_work_relative": float(np.abs(work).max() / put_in),
                     "min_rope_tension_N": float(out["rope_tension_raw"].min())})
    return rows


def static_check():
    P = JibCraneParameters()
    rows = []
    for m in (2, 4, 8):
        fp = FlexibleJibParameters(modes=m, pedestal_mass=2.0e4, pedestal_com=(0.5, -0.3, 0.5))
        crane = FlexibleJibCrane(P, fp, VesselMotion())
        L, EI, c, g = P.jib_length, crane.EI_luffing_plane, np.cos(P.luffing_angle), P.gravity
        tip_load = (fp.element_mass + P.load_mass) * g
        theory = tip_load * c * L**3 / (3 * EI) + crane.mass_per_length * g * c * L**4 / (8 * EI)
        model = float(-crane.q_static[2:2 + m // 2].sum())
        s = crane.static_outputs
        rows.append({"m": m, "tip_deflection_model_m": model, "tip_deflection_beam_theory_m": theory,
                     "relative_error": (model - theory) / theory,
                     "reactions": [s[k] for k in ("F_x", "F_y", "F_z", "M_x", "M_y", "M_z")],
                     "total_weight_N": crane.total_mass * g,
                     "luffing_drive_torque_Nm": float(crane.preload[1])})
    return rows


def plot(path, t_s, idle_s, ctrl_s, idle_b, ctrl_b, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(3, 2, figsize=(12, 10), sharex=True)
    for k, (name, label) in enumerate((("load_x", "x_L - x_L(0) [m]"), ("load_y", "y_L - y_L(0) [m]"),
                                       ("load_z", "z_L - z_L(0) [m]"))):
        a = ax.flat[k]
        a.plot(idle_b["t"], idle_b[name] - idle_b[name][0], color="0.55", label="idle, full model")
        a.plot(t_s, idle_s.y[name] - idle_s.y[name][0], color="k", ls=":", lw=1, label="idle, simplified")
        a.plot(ctrl_b["t"], ctrl_b[name] - ctrl_b[name][0], color="C0", label="controlled, full model")
        a.plot(t_s, ctrl_s.y[name] - ctrl_s.y[name][0], color="C1", ls="--", label="controlled, simplified")
        a.set_ylabel(label)
    ax.flat[0].legend(loc="upper right", fontsize=8)
    a = ax.flat[3]
    a.plot(idle_b["t"], idle_b["dynamic_coefficient"], color="0.55", label="idle, full model")
    a.plot(t_s, idle_s.y["dynamic_coefficient"], color="k", ls=":", lw=1, label="idle, simplified")
    a.plot(ctrl_b["t"], ctrl_b["dynamic_coefficient"], color="C3", label="controlled, full model")
    a.plot(t_s, ctrl_s.y["dynamic_coefficient"], color="C1", ls="--", label="controlled, simplified")
    a.set_ylabel("eta = S / (m_L g)  (10.58)")
    a.legend(loc="upper right", fontsize=8)
    a = ax.flat[4]
    for c, name in zip(("C0", "C2", "C4"), ("load_x", "load_y", "load_z")):
        a.plot(ctrl_b["t"], 1e3 * (ctrl_b[name] - ctrl_b[name][0]), color=c, label=name[-1] + ", full model")
    a.set_ylabel("controlled residual [mm]")
    a.legend(loc="upper right", fontsize=8)
    a = ax.flat[5]
    a.plot(idle_b["t"], 1e3 * idle_b["tip_deflection_dynamic"], color="0.55", label="idle")
    a.plot(ctrl_b["t"], 1e3 * ctrl_b["tip_deflection_dynamic"], color="C0", label="controlled")
    a.set_ylabel("jib tip deflection - static [mm]")
    a.legend(loc="upper right", fontsize=8)
    for a in ax[2]:
        a.set_xlabel("t [s]")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def main(argv=None):
    args, command = arguments("flexible_jib_crane.py", __doc__, "20 s runs, 1 repeat, m = 2 and 4", argv)
    load0 = load_average()
    horizon, repeats, ms = (20.0, 1, (2, 4)) if args.quick else (60.0, 3, (2, 4, 8))
    t_start = time.perf_counter()

    log(f"solving the simplified OCP over {horizon:g} s (IPOPT) ...")
    ocp = problem(horizon)
    P, motion = ocp.setup.parameters, ocp.setup.motion
    t0 = time.perf_counter()
    opt = ocp.solve("ipopt", threads=2)
    solve_s = time.perf_counter() - t0
    idle_s = ocp.simulate()
    ik = simulate_ik(ocp)
    drives = {"idle": None, "ipopt": drive_functions_from_result(opt), "ik": drive_functions_from_result(ik)}

    log("timing m = " + ", ".join(map(str, ms)) + " ...")
    rows = [timing(P, motion, drives["ipopt"], horizon, m, repeats) for m in ms]
    m4 = next(r for r in rows if r["m"] == 4)
    met = m4["wall_s"] < TARGET_S

    log("replays on the full model (m = 4) ...")
    crane = FlexibleJibCrane(P, FlexibleJibParameters(), motion)
    full = {k: crane.simulate(d, horizon) for k, d in drives.items()}
    replay = {
        "simplified": {"idle": simplified_residuals(idle_s), "ipopt": simplified_residuals(opt),
                       "ik": simplified_residuals(ik)},
        "full": {k: full_residuals(o) for k, o in full.items()},
    }
    details = {}
    for k, o in full.items():
        R = o["reactions"]
        details[k] = {"drive_errors": drive_errors(o, crane),
                      "tip_deflection_dynamic_peak_m": float(o["tip_deflection_dynamic"].max()),
                      "tip_deflection_static_m": float(crane.static_outputs["tip_dx"]**2
                                                       + crane.static_outputs["tip_dz"]**2) ** 0.5,
                      "reactions_min": R.min(axis=0).tolist(), "reactions_max": R.max(axis=0).tolist(),
                      "min_rope_tension_N": float(o["rope_tension_raw"].min()),
                      "newton_iterations_per_step": o["stats"]["newton_iterations_per_step"]}

    log("stiff limit ...")
    conv = []
    for factor in (1.0, 10.0, 100.0, 1000.0):
        c = FlexibleJibCrane(P, FlexibleJibParameters().stiffened(factor), motion)
        row = {"factor": factor, "jib_first_mode_rad_s": float(c.jib_frequencies[0])}
        for k, ref in (("idle", idle_s), ("ipopt", opt)):
            o = full[k] if factor == 1.0 else c.simulate(drives[k], horizon)
            row[f"{k}_rms_m"], row[f"{k}_peak_m"] = deviation_from(o, ref)
        conv.append(row)

    log("time step ...")
    steps = []
    ref = FlexibleJibCrane(P, FlexibleJibParameters(), motion).simulate(drives["ipopt"], horizon, time_step=0.00125,
                                                                         record_every=20)
    for h in (0.005, 0.0025):
        o = crane.simulate(drives["ipopt"], horizon, time_step=h, record_every=int(round(0.025 / h)))
        steps.append({"time_step_s": h,
                      "load_max_diff_m": float(max(np.abs(o[f"load_{a}"] - ref[f"load_{a}"]).max() for a in "xyz")),
                      "eta_max_diff": float(np.abs(o["dynamic_coefficient"] - ref["dynamic_coefficient"]).max()),
                      "tip_max_diff_m": float(np.abs(o["tip_deflection"] - ref["tip_deflection"]).max()),
                      "wall_s": o["stats"]["wall_s"]})

    log("statics, energy ...")
    statics = static_check()
    energy = energy_check((0.005, 0.0025, 0.00125))

    out_dir = Path(args.out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    stem = "flexible_jib_crane_quick" if args.quick else "flexible_jib_crane"
    plot(out_dir / f"{stem}.png", opt.t, idle_s, opt, full["idle"], full["ipopt"],
         f"Jib crane, base motion (10.57), {horizon:g} s: simplified-model IPOPT drives replayed on the full model "
         "(m = 4)")

    prov = environment(command, load0, load_average())
    fp = FlexibleJibParameters()
    data = {"provenance": prov, "horizon_s": horizon, "repeats": repeats,
            "full_model": fp.to_dict(), "ipopt_solve_s": solve_s,
            "simplified_goal": {"idle": idle_s.objective, "ipopt": opt.objective, "ik": ik.objective},
            "timing": rows, "target_s_for_m4": TARGET_S, "target_met": met,
            "replay": replay, "replay_details": details, "stiff_limit": conv, "time_step": steps,
            "statics": statics, "energy": energy,
            "benchmark_wall_s": time.perf_counter() - t_start}
    write_json(out_dir / f"{stem}.json", data)

    L = []
    L += [f"# The jib crane's full (flexible-jib) model{' (quick)' if args.quick else ''}", "",
          *header_lines(prov, data["benchmark_wall_s"]),
          f"- scenario: problems/jib_crane_aux.yaml (base motion (10.57)), horizon {horizon:g} s; full model "
          "`offshore_ocp/devices/jib_crane/full_model.py` with its default `full_model` data (box 0.6 x 0.6 x 0.016 "
          "m, "
          f"E 2.1e11 Pa, 7850 kg/m^3, 2 % jib damping, element 500 kg, drive springs 2e9 N m/rad (drum 2e8), "
          f"critically damped), Newmark (trapezoidal) step {fp.time_step * 1e3:g} ms",
          f"- drives: IPOPT on the simplified model over {horizon:g} s (solve {solve_s:.1f} s, goal "
          f"{opt.objective:.3g}; "
          f"idle {idle_s.objective:.5g}), and the quasi-static IK drives (goal {ik.objective:.3g} on the simplified "
          "model)",
          "", f"## Run time of a {horizon:g} s full-model run (IPOPT drives), median of {repeats}", "",
          "| m | coordinates (14 + m) | steps | build (s) | simulate (s) | Newton its/step | jib modes (rad/s) | "
          "static tip deflection (m) | x, y, z peak residual (mm) |",
          "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        res = r["residuals"]
        L.append(f"| {r['m']} | {r['coordinates']} | {r['steps']} | {r['build_s']:.2f} | {r['wall_s']:.2f} | "
                 f"{r['newton_iterations_per_step']:.2f} | {', '.join(f'{w:g}' for w in r['jib_frequencies_rad_s'])} | "
                 f"{r['static_tip_deflection_m']:.4f} | "
                 f"{res['x_peak_m'] * 1e3:.2f}, {res['y_peak_m'] * 1e3:.2f}, {res['z_peak_m'] * 1e3:.2f} |")
    L += ["", f"**Target: under {TARGET_S:g} s for m = 4 -- {'MET' if met else 'MISSED'}** "
          f"(median {m4['wall_s']:.2f} s for {horizon:g} s).", "",
          "## Replay: load residual about its start, drives idle vs controlled (Figs. 10.20-10.23)", "",
          f"Figure: `{stem}.png`.", "",
          "| model | drives | x RMS / peak (m) | y RMS / peak (m) | z RMS / peak (m) | goal (10.59) | eta min .. max |",
          "|---|---|---|---|---|---|---|"]
    for model in ("simplified", "full"):
        for k, label in (("idle", "idle"), ("ipopt", "IPOPT (optimised)"), ("ik", "IK (quasi-static)")):
            r = replay[model][k]
            L.append(f"| {model} | {label} | {r['x_rms_m']:.3g} / {r['x_peak_m']:.3g} | {r['y_rms_m']:.3g} / "
                     f"{r['y_peak_m']:.3g} | {r['z_rms_m']:.3g} / {r['z_peak_m']:.3g} | {r['goal']:.4g} | "
                     f"{r['eta_min']:.4f} .. {r['eta_max']:.4f} |")
    L += ["", "Full model, m = 4:", "",
          "| drives | drive error max / relative: slewing, luffing, drum, gamma, theta | dynamic tip deflection peak "
          "(m) | "
          "F_z min .. max (kN) | M_y min .. max (kN m) |", "|---|---|---|---|---|"]
    for k in ("idle", "ipopt", "ik"):
        d = details[k]
        rel = lambda x: "-" if x is None else f"{x:.2g}"
        e = ", ".join(f"{d['drive_errors'][n]['max_rad']:.2g} / {rel(d['drive_errors'][n]['relative'])}"
                      for n in DRIVE_NAMES)
        L.append(f"| {k} | {e} | {d['tip_deflection_dynamic_peak_m']:.4f} | "
                 f"{d['reactions_min'][2] / 1e3:.1f} .. {d['reactions_max'][2] / 1e3:.1f} | "
                 f"{d['reactions_min'][4] / 1e3:.0f} .. {d['reactions_max'][4] / 1e3:.0f} |")
    L += ["", "(drive errors relative to the largest commanded angle; slewing, commanded 0, relative to 1 rad; "
          "the static tip deflection is "
          f"{details['idle']['tip_deflection_static_m']:.4f} m)", "",
          "## Stiff limit: jib E and every drive spring x factor (dampers at their damping ratios)", "",
          "Deviation |(r_L - r_L(0))_full - (r_L - r_L(0))_simplified|:", "",
          "| factor | first jib mode (rad/s) | idle drives RMS / peak (m) | IPOPT drives RMS / peak (m) |",
          "|---|---|---|---|"]
    for r in conv:
        L.append(f"| {r['factor']:g} | {r['jib_first_mode_rad_s']:.1f} | {r['idle_rms_m']:.3g} / "
                 f"{r['idle_peak_m']:.3g} | "
                 f"{r['ipopt_rms_m']:.3g} / {r['ipopt_peak_m']:.3g} |")
    L += ["", "## Time step (IPOPT drives, against h = 1.25 ms)", "",
          "| h (ms) | load max diff (m) | eta max diff | tip deflection max diff (m) | simulate (s) "
          "|", "|---|---|---|---|---|"]
    for r in steps:
        L.append(f"| {r['time_step_s'] * 1e3:g} | {r['load_max_diff_m']:.2g} | {r['eta_max_diff']:.2g} | "
                 f"{r['tip_max_diff_m']:.2g} | {r['wall_s']:.2f} |")
    L += ["", "## Statics (deck at rest; pedestal 2e4 kg at (0.5, -0.3, 0.5) m for the reactions)", "",
          "| m | tip deflection model (m) | beam theory (m) | error | F_z / weight - 1 | M_x, M_y (kN m) | luffing "
          "drive (kN m) |",
          "|---|---|---|---|---|---|---|"]
    for r in statics:
        R = r["reactions"]
        L.append(f"| {r['m']} | {r['tip_deflection_model_m']:.5f} | {r['tip_deflection_beam_theory_m']:.5f} | "
                 f"{r['relative_error'] * 100:+.2f} % | {R[2] / r['total_weight_N'] - 1:.1e} | "
                 f"{R[3] / 1e3:.2f}, {R[4] / 1e3:.2f} | {r['luffing_drive_torque_Nm'] / 1e3:.2f} |")
    L += ["", "## Energy, deck at rest, no damping, 20 s (load swing + bounce + jib vibration)", "",
          "| h (ms) | energy put in (J) | max drift / put in | rope-stiffness work / put in |", "|---|---|---|---|"]
    for r in energy:
        L.append(f"| {r['time_step_s'] * 1e3:g} | {r['energy_put_in_J']:.1f} | {r['max_drift_relative']:.2g} | "
                 f"{r['rope_stiffness_work_relative']:.2g} |")
    L += ["", f"Benchmark wall time {data['benchmark_wall_s']:.0f} s."]
    write_markdown(out_dir / stem, L)
    print("\n".join(L))


if __name__ == "__main__":
    main()
