"""Benchmark: the jib crane's closed-loop load stabilisation of section 10.3.5 (Figs. 10.30-10.33).

    python -m benchmarks.jib_closed_loop [--quick] [--out-dir DIR]

The drive functions (feedforward) are computed for the nominal sea of
``problems/jib_crane_aux.yaml`` (10.57); the plant's sea has every harmonic amplitude 10 %
larger (the document's Figs. 10.31-10.33). The set-point is the nominal model's rest
position r_L0 (the scaled sea moves it by ~1e-4 m). Feedforward sources:

- ``IK``: the quasi-static inverse-kinematics drives of 10.3.3 (the document's choice),
  over 60 s;
- ``IPOPT 20 s`` / ``IPOPT 60 s``: the optimal drives (multiple shooting with the file's
  drive limits) for horizons of 20 s and 60 s (``--quick``: only 20 s).

Cases: drives idle; feedforward only (open loop); feedforward + P; feedforward + PID
(anti-windup by back-calculation), with the gain rules of
``offshore_ocp.devices.jib_crane.loop.rule_gains``; plus the PID with a 50 ms measurement
delay (IK feedforward) and, for reference, the feedforward on the sea it was computed for.
Metrics over <0, 20 s> and <0, 60 s>: RMS and peak load-position error in x, y, z, the goal
(10.59) int |r_L - r_L0|^2 dt, and the dynamic coefficient eta (10.58) min/max (also
after the first 5 s, without the start transient).

Writes ``<out-dir>/jib_closed_loop.md``, ``.json`` and ``.png`` (``--quick``: ``*_quick.*``).
"""
import math
import os
import platform
import sys
import time
from datetime import datetime, timezone
from pathlib import Path

import casadi
import numpy as np
import scipy
import yaml

import offshore_ocp
from offshore_ocp.devices import build_problem
from offshore_ocp.devices.jib_crane.drives import Feedforward
from offshore_ocp.devices.jib_crane.loop import JibCraneLoop
from offshore_ocp.io.config import parse_config
from offshore_ocp.io.results import write_json

from .harness import arguments, cpu_name, git_commit

ROOT = Path(__file__).resolve().parent.parent
PROBLEM = "problems/jib_crane_aux.yaml"
WAVE_SCALE = 1.1
WINDOWS = (20.0, 60.0)
CASES = ("idle", "open-loop", "p", "pid")
CASE_LABEL = {"idle": "drives idle", "open-loop": "feedforward only", "p": "feedforward + P",
              "pid": "feedforward + PID", "pid-delay": "feedforward + PID, 50 ms delay",
              "nominal-open-loop": "feedforward only, nominal sea"}
DELAY = 0.05
LATE = 5.0                   # eta after the start transient


def problem(horizon):
    data = yaml.safe_load((ROOT / PROBLEM).read_text())
    data["horizon_s"] = float(horizon)
    return build_problem(parse_config(data, source=str(ROOT / PROBLEM)))


def provenance(command, runtime=None):
    commit, dirty = git_commit()
    cpu = cpu_name()
    return {"date_utc": datetime.now(timezone.utc).isoformat(timespec="seconds"),
            "machine": f"{platform.platform()}, {cpu}, {os.cpu_count()} CPUs",
            "versions": {"offshore_ocp": offshore_ocp.__version__, "casadi": casadi.__version__,
                         "numpy": np.__version__, "scipy": scipy.__version__,
                         "python": platform.python_version()},
            "git_commit": commit, "git_dirty": dirty,
            "command": command,
            "runtime_s": runtime}


def late_eta(run):
    t, eta = run.result.t, run.result.y["dynamic_coefficient"]
    m = t >= LATE
    return float(eta[m].min()), float(eta[m].max())


def late_errors(run, target):
    """RMS and peak load error over <5 s, end of run>: without the start transient."""
    t = run.result.t
    m = t >= LATE
    e = np.vstack([run.result.y[n][m] for n in ("load_x", "load_y", "load_z")]) - target.reshape(3, 1)
    dur = t[m][-1] - t[m][0]
    rms = np.sqrt(np.trapezoid(e ** 2, t[m], axis=1) / dur)
    return {"window": f"{LATE:g}-{t[-1]:g}s", "rms_m": dict(zip("xyz", map(float, rms))),
            "peak_m": dict(zip("xyz", map(float, np.abs(e).max(axis=1))))}


def summarise(run, target):
    return {"case": run.case, "metrics": run.metrics, "usage": run.usage,
            "eta_after_5s": late_eta(run), "after_5s": late_errors(run, target),
            "wall_time_s": run.result.stats["wall_time_s"],
            "controller_time_s": run.result.stats["controller_time_s"]}


def run_source(name, ff, horizon, loop, nominal_loop, delay_loop, log):
    out = {}
    for case in (CASES if name == "IK" else CASES[1:]):      # idle: the same for every feedforward
        t0 = time.perf_counter()
        out[case] = loop.run(ff, case, horizon, windows=WINDOWS)
        log(f"  {name:12s} {case:10s} {time.perf_counter() - t0:6.2f} s")
    if delay_loop is not None:
        out["pid-delay"] = delay_loop.run(ff, "pid", horizon, windows=WINDOWS)
    out["nominal-open-loop"] = nominal_loop.run(ff, "open-loop", horizon, windows=WINDOWS)
    return out


# ---- report ---------------------------------------------------------------------------------
def fmt(v, digits=3):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "-"
    return f"{v:.{digits}g}"


def table(sources):
    head = ("| feedforward | case | window | RMS x / y / z (m) | peak x / y / z (m) | RMS norm (m) | "
            "goal (10.59) (m^2 s) | eta min / max | eta min / max, t >= 5 s |")
    rows = [head, "|---" * 9 + "|"]
    for src, runs in sources.items():
        for case, s in runs.items():
            for w, m in s["metrics"].items():
                rms = " / ".join(fmt(m["rms_m"][a]) for a in "xyz")
                peak = " / ".join(fmt(m["peak_m"][a]) for a in "xyz")
                late = s["eta_after_5s"]
                rows.append(f"| {src} | {CASE_LABEL[case]} | {w} | {rms} | {peak} | {fmt(m['rms_norm_m'])} | "
                            f"{fmt(m['goal'], 4)} | {m['eta_min']:.3f} / {m['eta_max']:.3f} | "
                            f"{late[0]:.3f} / {late[1]:.3f} |")
    return "\n".join(rows)


def late_table(sources):
    rows = ["| feedforward | case | window | RMS x / y / z (m) | peak x / y / z (m) |", "|---|---|---|---|---|"]
    for src, runs in sources.items():
        for case, s in runs.items():
            if case == "idle":
                continue
            a = s["after_5s"]
            rows.append(f"| {src} | {CASE_LABEL[case]} | {a['window']} | "
                        + " / ".join(fmt(a["rms_m"][k]) for k in "xyz") + " | "
                        + " / ".join(fmt(a["peak_m"][k]) for k in "xyz") + " |")
    return "\n".join(rows)


def ratio_statements(sources):
    """Statements computed from the numbers: feedback vs feedforward alone."""
    lines = []
    for src, runs in sources.items():
        ol = runs["open-loop"]["metrics"]
        for case in ("p", "pid"):
            m = runs[case]["metrics"]
            for w in m:
                red = {a: 1 - m[w]["rms_m"][a] / ol[w]["rms_m"][a] for a in "xyz"}
                goal = m[w]["goal"] / ol[w]["goal"]
                peak = {a: 1 - m[w]["peak_m"][a] / ol[w]["peak_m"][a] for a in "xyz"}
                txt = ", ".join(f"{a} {100 * r:+.0f} %" for a, r in red.items())
                ptxt = ", ".join(f"{a} {100 * r:+.0f} %" for a, r in peak.items())
                worse = [a for a, r in red.items() if r <= 0]
                note = (f" **Feedback does not reduce the RMS error in {', '.join(worse)}.**" if worse else "")
                lines.append(f"- {src}, {CASE_LABEL[case]} vs feedforward only, {w}: RMS error reduced by "
                             f"{txt}; peak reduced by {ptxt}; goal x{goal:.3g}.{note}")
    return lines


def transient_statements(loop_runs, target):
    """Where the peak errors are: in the start transient or not."""
    lines = []
    for src, runs in loop_runs.items():
        for case in ("p", "pid"):
            run = runs[case]
            t = run.result.t
            e = np.vstack([run.result.y[n] for n in ("load_x", "load_y", "load_z")]) - target.reshape(3, 1)
            parts = []
            for i, a in enumerate("xyz"):
                k = int(np.argmax(np.abs(e[i])))
                late = np.abs(e[i][t >= LATE]).max()
                where = "start transient" if t[k] < LATE else "steady state"
                parts.append(f"{a} {abs(e[i][k]):.3g} m at t = {t[k]:.2f} s ({where}; after 5 s {late:.3g} m)")
            lines.append(f"- {src}, {CASE_LABEL[case]}: peak errors " + "; ".join(parts) + ".")
    return lines


def feedforward_statements(sources):
    lines = []
    idle = sources["IK"]["idle"]["metrics"]
    for src, runs in sources.items():
        ol, nom = runs["open-loop"]["metrics"], runs["nominal-open-loop"]["metrics"]
        for w in ol:
            lines.append(f"- {src}, feedforward only, {w}: goal {ol[w]['goal']:.4g} on the larger sea vs "
                         f"{nom[w]['goal']:.3g} on the nominal one and {idle[w]['goal']:.4g} with the drives "
                         f"idle (x{ol[w]['goal'] / idle[w]['goal']:.2g} of idle).")
    ref = sources["IK"]
    for src, runs in sources.items():
        if src == "IK":
            continue
        diffs = [abs(runs[c]["metrics"][w]["rms_norm_m"] / ref[c]["metrics"][w]["rms_norm_m"] - 1)
                 for c in ("open-loop", "p", "pid") for w in runs[c]["metrics"]]
        lines.append(f"- {src} vs IK feedforward on the larger sea: RMS norms differ by at most "
                     f"{100 * max(diffs):.2g} % (open loop, P, PID; all windows).")
    return lines


def p_vs_pid_statements(sources):
    lines = []
    for src, runs in sources.items():
        p, pid = runs["p"]["after_5s"], runs["pid"]["after_5s"]
        parts = []
        for a in "xyz":
            r = pid["rms_m"][a] / p["rms_m"][a]
            verdict = "PID better" if r < 0.95 else ("no real difference" if r <= 1.05 else "P better")
            parts.append(f"{a} PID/P = {r:.2f} ({verdict})")
        lines.append(f"- {src}, RMS after 5 s: " + ", ".join(parts) + ".")
    return lines


def eta_statements(loop_runs, sources):
    lines = []
    for src, runs in loop_runs.items():
        for case in ("open-loop", "p", "pid", "nominal-open-loop"):
            if case not in runs:
                continue
            R = runs[case].result
            eta, t = R.y["dynamic_coefficient"], R.t
            i, j = int(np.argmin(eta)), int(np.argmax(eta))
            late = sources[src][case]["eta_after_5s"]
            lines.append(f"- {src}, {CASE_LABEL[case]}: eta {eta[i]:.3f} (t = {t[i]:.2f} s) .. {eta[j]:.3f} "
                         f"(t = {t[j]:.2f} s); after 5 s {late[0]:.3f}..{late[1]:.3f}.")
    return lines


def usage_table(sources):
    rows = ["| feedforward | case | drum rate / limit (rad/s) | drum acc. / limit (rad/s^2) | "
            "theta rate / limit | theta acc. / limit | gamma rate / limit | gamma acc. / limit | "
            "time at acc. limit (drum / theta / gamma) |",
            "|---|---|---|---|---|---|---|---|---|"]
    for src, runs in sources.items():
        for case, s in runs.items():
            if case == "idle":
                continue
            u = s["usage"]
            cells = []
            for d in ("drum_angle", "theta", "gamma"):
                cells.append(f"{u[d]['peak_rate']:.3g} / {u[d]['rate_limit']:.3g}")
                cells.append(f"{u[d]['peak_acceleration']:.3g} / {u[d]['acceleration_limit']:.3g}")
            sat = " / ".join(f"{100 * u[d]['at_acceleration_limit']:.1f} %" for d in ("drum_angle", "theta", "gamma"))
            rows.append(f"| {src} | {CASE_LABEL[case]} | " + " | ".join(cells) + f" | {sat} |")
    return "\n".join(rows)


def plot(runs, target, path, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(4, 1, figsize=(11, 11), sharex=True)
    styles = {"open-loop": dict(color="0.45", lw=1.2, label="without control system (feedforward only)"),
              "p": dict(color="C0", lw=1.0, label="with control system, P"),
              "pid": dict(color="C3", lw=1.0, label="with control system, PID")}
    for case, st in styles.items():
        R = runs[case].result
        for k, (name, lab) in enumerate((("load_x", "x_L - x_L0 [m]"), ("load_y", "y_L - y_L0 [m]"),
                                         ("load_z", "z_L - z_L0 [m]"))):
            ax[k].plot(R.t, R.y[name] - target[k], **st)
            ax[k].set_ylabel(lab)
        ax[3].plot(R.t, R.y["dynamic_coefficient"], **st)
    ax[3].set_ylabel("dynamic coefficient eta (10.58)")
    ax[3].set_xlabel("t [s]")
    for a in ax:
        a.grid(alpha=0.3)
    ax[0].legend(loc="upper right", fontsize=8)
    ax[0].set_title(title)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def gains_lines(loop, kind):
    g = loop.gains(kind)
    out = []
    for axis in ("radial", "tangential", "z"):
        lg = g[axis]
        tf = lg.derivative_filter if lg.derivative_filter is not None else (lg.kd / (10 * lg.kp) if lg.kd else None)
        out.append(f"  - {axis}: kp = {lg.kp:.4g}, ki = {lg.ki:.4g} 1/s, kd = {lg.kd:.4g} s"
                   + (f", derivative filter Tf = {tf:.3g} s" if tf else ""))
    out.append(f"  - z measurement low-pass (2nd order, critically damped): {g['z_filter_rad_s']:.3g} rad/s")
    return out


def margins_table(loop):
    rows = ["| controller | loop | gain margin | phase margin (deg) | max sensitivity | "
            "attenuation at 0.52 / 1.04 / 1.56 rad/s |", "|---|---|---|---|---|---|"]
    for kind in ("p", "pid"):
        for axis, m in loop.margins(kind).items():
            att = " / ".join(f"{v:.2f}" for v in m["attenuation_at_rad_s"].values())
            rows.append(f"| {kind.upper()} | {axis} | {fmt(m['gain_margin'])} | {fmt(m['phase_margin_deg'])} | "
                        f"{m['max_sensitivity']:.2f} | {att} |")
    return "\n".join(rows)


def main(argv=None):
    args, command = arguments("jib_closed_loop.py", __doc__, "no 60 s IPOPT solve; files *_quick.*", argv)
    start = time.perf_counter()
    out_dir = Path(args.out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    stem = "jib_closed_loop_quick" if args.quick else "jib_closed_loop"
    log = (lambda s: print(s, file=sys.stderr, flush=True))

    ocp20 = problem(20.0)
    params, motion = ocp20.setup.parameters, ocp20.setup.motion
    loop = JibCraneLoop.from_ocp(ocp20, wave_scale=WAVE_SCALE)
    nominal_loop = JibCraneLoop.from_ocp(ocp20)
    delay_loop = JibCraneLoop.from_ocp(ocp20, wave_scale=WAVE_SCALE, delay=DELAY)

    from offshore_ocp.devices.jib_crane.ik import IkDriveFunctions
    feedforwards, solve_info = {}, {}
    t0 = time.perf_counter()
    ik = IkDriveFunctions.solve(params, motion, 60.0)
    solve_info["IK"] = {"time_s": time.perf_counter() - t0, **ik.summary()}
    feedforwards["IK"] = (Feedforward.from_ik(ik), 60.0)
    for horizon in ((20.0,) if args.quick else (20.0, 60.0)):
        ocp = ocp20 if horizon == 20.0 else problem(horizon)
        t0 = time.perf_counter()
        res = ocp.solve("ipopt", threads=2)
        name = f"IPOPT {horizon:g} s"
        solve_info[name] = {"time_s": time.perf_counter() - t0, "objective": float(res.objective),
                            "success": bool(res.success), "intervals": ocp.intervals}
        log(f"{name}: goal {res.objective:.3g} in {solve_info[name]['time_s']:.1f} s")
        feedforwards[name] = (Feedforward.from_result(res, source=name), horizon)

    loop_runs, sources = {}, {}
    for name, (ff, horizon) in feedforwards.items():
        runs = run_source(name, ff, horizon, loop, nominal_loop, delay_loop if name == "IK" else None, log)
        loop_runs[name] = runs
        sources[name] = {case: summarise(r, loop.target) for case, r in runs.items()}

    plot(loop_runs["IK"], loop.target, out_dir / f"{stem}.png",
         f"Jib crane, sea +{100 * (WAVE_SCALE - 1):.0f} % vs the drives' (10.57): load position, "
         f"IK feedforward (10.3.3)")
    runtime = time.perf_counter() - start
    prov = provenance(command, runtime)
    fr = loop.frequencies
    servo = loop.servo_bandwidth
    doc = {
        "provenance": prov,
        "problem": PROBLEM, "wave_scale": WAVE_SCALE,
        "target_r_L0_m": loop.target.tolist(),
        "plant_rest_position_m": np.asarray(loop.plant.rest.r_L0).tolist(),
        "controller_period_s": loop.period, "substeps": loop.substeps, "servo_bandwidth_rad_s": servo,
        "servo_braking_fraction": 0.5,
        "limits": {k: vars(v) for k, v in loop.limits.items()},
        "frequencies": fr, "sensitivities": {k: (v.tolist() if hasattr(v, "tolist") else v)
                                             for k, v in loop.sensitivity.items()},
        "gains": {kind: {a: (g.as_dict() if hasattr(g, "as_dict") else g) for a, g in loop.gains(kind).items()}
                  for kind in ("p", "pid")},
        "linear_margins": {kind: loop.margins(kind) for kind in ("p", "pid")},
        "feedforward_solves": solve_info,
        "results": sources,
    }
    # unbounded limits are written as null, not "inf"
    write_json(out_dir / f"{stem}.json", doc, indent=1, non_finite=lambda v: None)

    md = [f"# Jib crane: closed-loop load stabilisation (10.3.5), sea +{100 * (WAVE_SCALE - 1):.0f} %", "",
          f"- date (UTC): {prov['date_utc']}",
          f"- machine: {prov['machine']}",
          "- versions: " + ", ".join(f"{k} {v}" for k, v in prov["versions"].items()),
          f"- git commit: {prov['git_commit']}" + (" (with uncommitted changes)" if prov["git_dirty"] else ""),
          f"- command: `{prov['command']}` (run from the repository root)",
          f"- total runtime: {runtime:.1f} s", "",
          "## Set-up", "",
          f"- problem: `{PROBLEM}`; the plant's sea has every harmonic amplitude of (10.57) x{WAVE_SCALE} "
          "(translations and angles), the drive functions are those of the nominal sea.",
          f"- set-point: the nominal model's rest position r_L0 = {np.round(loop.target, 6).tolist()} m "
          f"(the scaled sea's own rest position differs by "
          f"{np.linalg.norm(loop.plant.rest.r_L0 - loop.target):.1e} m).",
          f"- sampling: controller period {loop.period * 1e3:g} ms (zero-order hold), plant RK4 at "
          f"{loop.period / loop.substeps * 1e3:g} ms; the drives follow their commanded angles through "
          f"servos of bandwidth {servo:g} rad/s (critically damped, reference rate and acceleration fed "
          "forward, braking curve at 50 % of the acceleration limit), saturated at the file's drive limits "
          "(rope 2.5 m/s and 2.5 m/s^2, elements 30 deg, 20 deg/s, 20 deg/s^2).",
          f"- loop frequencies: pendulum w_p = sqrt(g/l) = {fr['pendulum_rad_s']:.4g} rad/s "
          f"(l = {fr['pendulum_length_m']:.4g} m), drag rate d = {fr['drag_rate_1_s']:.3g} 1/s, rope-load "
          f"axial w_a = {fr['axial_rad_s']:.4g} rad/s (damping ratio {fr['axial_damping_ratio']:.2g}).",
          f"- loop sensitivities (rest configuration): s_theta = {loop.sensitivity['theta']:.4g} m/rad "
          f"(radial), s_gamma = {loop.sensitivity['gamma']:.4g} m/rad (tangential: gamma > 0 moves D to -y), "
          f"s_alpha = {loop.sensitivity['drum_angle']:.4g} m/rad (vertical).",
          "- gains (controller outputs in metres of rope-end / rope displacement per metre of load error):",
          "  P (horizontal kp = k^2 - 1, closed-loop pendulum frequency k w_p, k = 2.5; z kp = 1):",
          *gains_lines(loop, "p"),
          "  PID (horizontal: triple closed-loop pole at -1.5 w_p; z: PI, kp = 1, ki = w_a / 4; "
          "anti-windup by back-calculation):",
          *gains_lines(loop, "pid"),
          "- feedforward solves: " + "; ".join(
              f"{k}: {v['time_s']:.1f} s" + (f", goal {v['objective']:.3g}" if "objective" in v else "")
              for k, v in solve_info.items()), "",
          "Linearised loops (servo, zero-order hold, pendulum / rope-load axial mode + z filter); "
          "attenuation = |1 / (1 + L)|, the load error with feedback over without, at the wave frequencies:", "",
          margins_table(loop), "",
          "## Results", "",
          "RMS and peak of the load's deviation from r_L0 over the window, goal (10.59) = int |r_L - r_L0|^2 dt "
          "(trapezoidal, 2.5 ms grid), eta = S / (m g) (10.58).", "",
          table(sources), "",
          "Without the start transient (t >= 5 s to the end of the run):", "",
          late_table(sources), "",
          "## Statements (computed from the table)", "",
          *feedforward_statements(sources),
          *ratio_statements(sources),
          *p_vs_pid_statements(sources),
          *transient_statements(loop_runs, loop.target),
          *eta_statements(loop_runs, sources), "",
          "## Drive usage", "",
          usage_table(sources), "",
          f"Figure: `{stem}.png` (IK feedforward, 60 s: load x, y, z without and with the control system, "
          "and eta; cf. Figs. 10.31-10.33).", ""]
    (out_dir / f"{stem}.md").write_text("\n".join(md))
    log(f"wrote {out_dir / stem}.md/.json/.png in {runtime:.1f} s")


if __name__ == "__main__":
    main()
