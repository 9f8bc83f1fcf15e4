"""``ocp verify`` for the A-frame: replay the optimised drum drive on the full RFEM model.

The drum angle is replayed as the cubic Hermite interpolant of the saved drum angle and
speed on the integration grid (exact for the piecewise-quadratic angle of a
piecewise-constant acceleration). The full model also runs with the drum idle, for the
comparison of the document's Fig. 10.12.
"""
import time

import numpy as np
from scipy.interpolate import CubicHermiteSpline

from ...analysis.statistics import half_peak_to_peak
from ...motion.vessel import vessel_motion
from .full_model import full_aframe_from_config
from .full_model_size import check_full_model_size

# what a trajectories.csv must hold to be replayed here
COLUMNS = ("t_s", "drum_angle_rad", "drum_speed_rad_s", "load_z_m", "rope_tension_N",
                  "idle_load_z_m")


#: a rope speed no winch reaches, m/s: the bound of a drive whose file sets no rope_speed limit
FASTEST_ROPE_M_S = 100.0


def check_size(cfg):
    """ValueError naming the keys of a full frame too large for this process's memory."""
    check_full_model_size(cfg)


def check_drive(cfg, traj, path):
    """ValueError naming the row of a drum angle that pays out or reels in more rope than
    the rope's length at rest, or a drum speed past the rope-speed limit (the file's, with
    a margin for the solver's tolerance, or a speed no winch reaches)."""
    a = cfg.aframe
    length = _distance(a.pulley, a.drum_centre) + _distance(a.pulley, a.load.start)
    limit = cfg.limits.rope_speed
    fastest = FASTEST_ROPE_M_S if limit is None else 1.01 * limit + 1e-6
    for column, bound, what in (("drum_angle_rad", length, f"the rope's length at rest, {length:.4g} m"),
                                ("drum_speed_rad_s", fastest, "the rope-speed limit, " + (
                                    f"{fastest:.4g} m/s" if limit is not None else
                                    f"{fastest:g} m/s (none set: a speed no winch reaches)"))):
        rope = a.drum_radius * np.abs(traj[column])
        if np.any(rope > bound):
            row = int(np.argmax(rope > bound))
            unit = "m" if column == "drum_angle_rad" else "m/s"
            raise ValueError(f"{path}:{row + 2}: {column} {traj[column][row]:.4g} moves the rope {rope[row]:.4g} "
                             f"{unit} (drum_radius x {column}), beyond {what}: not a drive of this A-frame")


def _distance(p, q):
    return float(np.linalg.norm(np.subtract(p, q)))


def depth_metrics(t, z, tension, target, horizon):
    e = z - target
    return {"residual_amplitude_m": half_peak_to_peak(t, z, horizon),
            "omega1_m2s": float(np.trapezoid(e**2, t)), "omega2_m": float(np.abs(e).max()),
            "peak_rope_tension_N": float(np.max(tension))}


def verify(cfg, traj, horizon):
    """Replay ``traj`` (the device's COLUMNS of a trajectories.csv) on the full model;
    returns (report dict, (full run, idle full run))."""
    fm = cfg.full_model
    t_build = time.perf_counter()
    frame = full_aframe_from_config(cfg)
    build_time = time.perf_counter() - t_build
    motion = vessel_motion(cfg)
    drive = CubicHermiteSpline(traj["t_s"], traj["drum_angle_rad"], traj["drum_speed_rad_s"])

    def drum(t):
        return drive(t), drive(t, 1)

    def idle(t):
        return np.zeros_like(t), np.zeros_like(t)

    runs = {}
    for name, d in (("full", drum), ("idle", idle)):
        t0 = time.perf_counter()
        runs[name] = frame.simulate(motion, d, horizon, fm.time_step_s, fm.drift_control, fm.baumgarte_rate)
        runs[name]["wall_time_s"] = time.perf_counter() - t0
    full, idle_full = runs["full"], runs["idle"]
    h = cfg.target_depth
    simplified = depth_metrics(traj["t_s"], traj["load_z_m"], traj["rope_tension_N"], h, horizon)
    full_block = depth_metrics(full["t"], full["load_z"], full["rope_tension"], h, horizon)
    full_block.update({
        "peak_servo_force_N": {"S_L": float(np.abs(full["servo_L"]).max()),
                               "S_R": float(np.abs(full["servo_R"]).max())},
        "peak_deck_reaction_N": {"A_L": float(np.linalg.norm(full["hinge_L"], axis=1).max()),
                                 "A_R": float(np.linalg.norm(full["hinge_R"], axis=1).max())},
        "peak_frame_tip_deflection_m": float(full["pulley_deflection"].max()),
        "max_constraint_violation_m": float(full["constraint_position"].max()),
        "wall_time_s": full["wall_time_s"],
    })
    idle_simplified = np.interp(idle_full["t"], traj["t_s"], traj["idle_load_z_m"])
    diff = idle_full["load_z"] - idle_simplified
    report = {
        "simplified": simplified,
        "full": full_block,
        "idle": {
            "simplified_amplitude_m": half_peak_to_peak(traj["t_s"], traj["idle_load_z_m"], horizon),
            "full_amplitude_m": half_peak_to_peak(idle_full["t"], idle_full["load_z"], horizon),
            "load_z_rms_difference_m": float(np.sqrt(np.mean(diff**2))),
            "load_z_peak_difference_m": float(np.abs(diff).max()),
        },
        "full_model": {
            "elements_per_beam": fm.elements_per_beam, "rigid_finite_elements": frame.chain.n_rfe,
            "generalised_coordinates": frame.n + 1,
            "frame_natural_frequencies_hz": frame.natural_frequencies_hz(6).tolist(),
            "time_step_s": full["time_step_s"], "drift_control": fm.drift_control,
            "mean_fixed_point_iterations": full["mean_iterations"],
            "static_pulley_deflection_m": float(np.linalg.norm(
                frame.P_pulley @ frame.q_static[: frame.n_frame])),
            "build_time_s": build_time,
        },
    }
    return report, (full, idle_full)


def format_report(report):
    s, f, i = report["simplified"], report["full"], report["idle"]
    return "\n".join([
        f"load amplitude, second half: idle {i['full_amplitude_m']:.4g} m (full model); "
        f"optimised {s['residual_amplitude_m']:.3g} m simplified -> {f['residual_amplitude_m']:.3g} m full",
        f"idle drum, full vs simplified load depth: RMS {i['load_z_rms_difference_m']:.3g} m, "
        f"peak {i['load_z_peak_difference_m']:.3g} m",
        f"full model: peak servomotor force {max(f['peak_servo_force_N'].values()) / 1e3:.4g} kN, "
        f"peak hinge reaction {max(f['peak_deck_reaction_N'].values()) / 1e3:.4g} kN, "
        f"pulley deflection {f['peak_frame_tip_deflection_m'] * 1e3:.3g} mm, run {f['wall_time_s']:.1f} s",
    ])


def plot(cfg, traj, runs, path):
    full, idle_full = runs
    plot_verify(cfg, traj, full, idle_full, path, cfg.name)


def plot_verify(cfg, traj, full, idle_full, path, title=""):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    h = cfg.target_depth
    fig, ax = plt.subplots(3, 1, figsize=(9, 9), sharex=True)
    ax[0].plot(traj["t_s"], traj["idle_load_z_m"] - h, color="0.6", label="idle drum, simplified")
    ax[0].plot(idle_full["t"], idle_full["load_z"] - h, color="k", ls="--", lw=1, label="idle drum, full RFEM")
    ax[0].plot(full["t"], full["load_z"] - h, color="C3", label="optimised, replayed on full RFEM")
    ax[0].set_ylabel("z_L - h [m]")
    ax[0].legend(loc="upper right", fontsize=8)
    ax[0].set_title(title or "A-frame: optimised drum drive verified on the full model")
    ax[1].plot(traj["t_s"], (traj["load_z_m"] - h) * 1e3, color="C0", label="optimised, simplified model")
    ax[1].plot(full["t"], (full["load_z"] - h) * 1e3, color="C3", label="optimised, full RFEM model")
    ax[1].set_ylabel("z_L - h [mm]")
    late = full["t"] >= full["t"][-1] / 4           # zoom past the start-up transient
    zoom = 1.5e3 * max(np.abs(full["load_z"][late] - h).max(), 1e-6)
    ax[1].set_ylim(-zoom, zoom)
    ax[1].legend(loc="upper right", fontsize=8)
    ax[2].plot(full["t"], full["servo_L"] / 1e3, label="servomotor S_L [kN]")
    ax[2].plot(full["t"], np.linalg.norm(full["hinge_L"], axis=1) / 1e3, label="|R_AL| [kN]")
    ax[2].plot(full["t"], full["pulley_deflection"] * 1e5, label="pulley deflection [0.01 mm]")
    ax[2].set_xlabel("t [s]")
    ax[2].legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
