"""Replaying drive functions on the jib crane's full model: drive callables from a result or
a trajectories table, residuals, drive errors, the verification report and its figure
(the document's Figs. 10.20-10.23)."""
import time as _time

import numpy as np
from scipy.interpolate import CubicHermiteSpline

from .full_model import COMMANDED, DRIVE_NAMES, REACTION_NAMES, FlexibleJibCrane


# ---- drive functions ----------------------------------------------------------------------------
def drive_functions_from_arrays(t, alpha, alpha_rate, theta, theta_rate, gamma, gamma_rate):
    """drive_functions(t) -> (angles, rates) (len(t), 3) in the order (alpha, theta, gamma): cubic
    Hermite interpolants of the angles with their rates (exact for the piecewise-quadratic
    angles of a piecewise-constant-acceleration drive sampled at its steps). Outside the
    sampled span the end values are held (rates 0)."""
    t = np.asarray(t, float)
    splines = [CubicHermiteSpline(t, np.asarray(x, float), np.asarray(xd, float))
               for x, xd in ((alpha, alpha_rate), (theta, theta_rate), (gamma, gamma_rate))]
    lo, hi = t[0], t[-1]

    def drive_functions(times):
        times = np.atleast_1d(np.asarray(times, float))
        tc = np.clip(times, lo, hi)
        ang = np.column_stack([s(tc) for s in splines])
        rate = np.column_stack([s(tc, 1) for s in splines])
        rate[(times < lo) | (times > hi)] = 0.0
        return ang, rate
    return drive_functions


def drive_functions_from_result(result):
    """drive_functions(t) from a simplified-model Result (states drum_angle, drum_speed, theta,
    theta_rate, gamma, gamma_rate)."""
    x = result.x
    return drive_functions_from_arrays(result.t, x["drum_angle"], x["drum_speed"], x["theta"], x["theta_rate"],
                              x["gamma"], x["gamma_rate"])


def drive_functions_from_table(table):
    """drive_functions(t) from a trajectories.csv mapping with columns t_s, drum_angle_rad,
    drum_speed_rad_s, theta_rad, theta_rate_rad_s, gamma_rad, gamma_rate_rad_s."""
    c = lambda k: np.asarray(table[k], float)
    return drive_functions_from_arrays(c("t_s"), c("drum_angle_rad"), c("drum_speed_rad_s"), c("theta_rad"),
                              c("theta_rate_rad_s"), c("gamma_rad"), c("gamma_rate_rad_s"))


def drive_errors(out, crane):
    """Largest drive error of each drive (rad) and relative to its largest commanded angle
    (slewing, commanded 0 here, relative to 1 rad; luffing relative to the luffing angle;
    None for a drive commanded to stay at 0, e.g. idle drives)."""
    scale = {"slewing": 1.0, "luffing": abs(crane.params.luffing_angle) or 1.0}
    for nm in COMMANDED:
        scale[nm] = float(np.abs(out[f"command_{nm}"]).max())
    err = {}
    for nm in DRIVE_NAMES:
        e = float(np.abs(out[f"error_{nm}"]).max())
        err[nm] = {"max_rad": e, "relative": e / scale[nm] if scale[nm] > 0 else None}
    return err


def residuals(out, reference=None):
    """Load residual about its start (or ``reference`` (3,)): RMS and peak of x, y, z (m),
    and the dynamic coefficient eta's range."""
    r0 = np.array([out["load_x"][0], out["load_y"][0], out["load_z"][0]]) if reference is None else reference
    res = {}
    for i, ax in enumerate(("x", "y", "z")):
        e = out[f"load_{ax}"] - r0[i]
        res[f"{ax}_rms_m"] = float(np.sqrt(np.mean(e**2)))
        res[f"{ax}_peak_m"] = float(np.abs(e).max())
    eta = out["dynamic_coefficient"]
    res["eta_min"], res["eta_max"] = float(eta.min()), float(eta.max())
    return res


# ---- `ocp verify` for the jib crane ---------------------------------------------------------------
def _table_residuals(t, x, y, z, eta):
    return residuals({"load_x": np.asarray(x), "load_y": np.asarray(y), "load_z": np.asarray(z),
                      "dynamic_coefficient": np.asarray(eta)}) | {
        "goal": float(np.trapezoid((x - x[0])**2 + (y - y[0])**2 + (z - z[0])**2, t))}


def verify(params, full_params, motion, traj, horizon=None):
    """Replay a trajectories.csv mapping (``ocp solve`` of the jib crane: t_s, the drive
    columns, load_{x,y,z}_m, dynamic_coefficient, idle_load_{x,y,z}_m,
    idle_dynamic_coefficient) on the full model, controlled and idle.

    Returns (report, controlled run, idle run): the report (JSON-ready) has, for the
    simplified model (from the table) and the full model, the load residual about its
    start (x, y, z RMS and peak, m), the goal (10.59) and eta's range, idle and controlled;
    for the full model also the drive errors, the jib tip's dynamic deflection, the base
    reactions' range (10.46) and the run time."""
    traj = {k: np.asarray(v, float) for k, v in traj.items()}
    horizon = float(traj["t_s"][-1]) if horizon is None else float(horizon)
    t0 = _time.perf_counter()
    crane = FlexibleJibCrane(params, full_params, motion)
    build = _time.perf_counter() - t0
    runs = {}
    for name, functions in (("controlled", drive_functions_from_table(traj)), ("idle", None)):
        t0 = _time.perf_counter()
        runs[name] = crane.simulate(functions, horizon)
        runs[name]["stats"]["run_s"] = _time.perf_counter() - t0
    t = traj["t_s"]
    simplified = {"controlled": _table_residuals(t, traj["load_x_m"], traj["load_y_m"], traj["load_z_m"],
                                                 traj["dynamic_coefficient"])}
    if "idle_load_x_m" in traj:
        simplified["idle"] = _table_residuals(t, traj["idle_load_x_m"], traj["idle_load_y_m"],
                                              traj["idle_load_z_m"], traj["idle_dynamic_coefficient"])
    full = {}
    for name, out in runs.items():
        r = residuals(out)
        r["goal"] = float(np.trapezoid((out["load_x"] - out["load_x"][0])**2 + (out["load_y"] - out["load_y"][0])**2
                                       + (out["load_z"] - out["load_z"][0])**2, out["t"]))
        R = out["reactions"]
        r.update({"drive_errors": drive_errors(out, crane),
                  "peak_tip_deflection_dynamic_m": float(out["tip_deflection_dynamic"].max()),
                  "reactions_min": dict(zip(REACTION_NAMES, R.min(axis=0).tolist())),
                  "reactions_max": dict(zip(REACTION_NAMES, R.max(axis=0).tolist())),
                  "min_rope_tension_N": float(out["rope_tension_raw"].min()),
                  "run_s": out["stats"]["run_s"], "time_step_s": out["stats"]["time_step_s"]})
        full[name] = r
    report = {"horizon_s": horizon, "simplified": simplified, "full": full,
              "full_model": crane.full.to_dict(), "build_s": build,
              "static_tip_deflection_m": float(np.hypot(crane.static_outputs["tip_dx"],
                                                        crane.static_outputs["tip_dz"])),
              "jib_frequencies_rad_s": sorted(set(np.round(crane.jib_frequencies, 3).tolist()))}
    return report, runs["controlled"], runs["idle"]


def plot_verify(path, traj, controlled, idle, title=None):
    """x, y, z of the load (about the start) and eta, idle vs controlled, full model (solid)
    and simplified model (dotted/dashed, from the table): the document's Figs. 10.20-10.23."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    t = np.asarray(traj["t_s"], float)
    fig, ax = plt.subplots(2, 2, figsize=(12, 7), sharex=True)
    for k, ax_name in enumerate("xyz"):
        a = ax.flat[k]
        col = f"load_{ax_name}"
        a.plot(idle["t"], idle[col] - idle[col][0], color="0.55", label="idle, full model")
        if f"idle_{col}_m" in traj:
            ref = np.asarray(traj[f"idle_{col}_m"], float)
            a.plot(t, ref - ref[0], color="k", ls=":", lw=1, label="idle, simplified")
        a.plot(controlled["t"], controlled[col] - controlled[col][0], color="C0", label="controlled, full model")
        ref = np.asarray(traj[f"{col}_m"], float)
        a.plot(t, ref - ref[0], color="C1", ls="--", label="controlled, simplified")
        a.set_ylabel(f"{ax_name}_L - {ax_name}_L(0) [m]")
    ax.flat[0].legend(loc="upper right", fontsize=8)
    a = ax.flat[3]
    a.plot(idle["t"], idle["dynamic_coefficient"], color="0.55", label="idle, full model")
    a.plot(controlled["t"], controlled["dynamic_coefficient"], color="C3", label="controlled, full model")
    a.plot(t, traj["dynamic_coefficient"], color="C1", ls="--", label="controlled, simplified")
    a.set_ylabel("eta = S / (m_L g)  (10.58)")
    a.legend(loc="upper right", fontsize=8)
    for a in ax[1]:
        a.set_xlabel("t [s]")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
