"""``ocp verify`` for the jib crane: replay the drive functions on the full (flexible-jib) model.

The document's Figs. 10.20-10.23: x, y, z of the load and the dynamic coefficient eta,
idle vs controlled, on the full model (Table 10.1), with the simplified model's own
trajectories beside them.
"""
import math

import numpy as np

from ...motion.vessel import vessel_motion
from .full_model_parameters import FlexibleJibParameters
from .problem import parameters
from .replay import plot_verify
from .replay import verify as replay

# what a trajectories.csv must hold to be replayed here
COLUMNS = ("t_s", "drum_angle_rad", "drum_speed_rad_s", "theta_rad", "theta_rate_rad_s",
                  "gamma_rad", "gamma_rate_rad_s", "load_x_m", "load_y_m", "load_z_m",
                  "dynamic_coefficient")


#: the drives' physical range: the element tilts below a right angle, their rates below a
#: turn per second, the rope paid out at most the schema's largest rope scale, at most a
#: rope speed no winch reaches
ELEMENT_TILT_RAD = math.pi / 2
ELEMENT_RATE_RAD_S = 2 * math.pi
ROPE_M = 1e4
ROPE_SPEED_M_S = 100.0


def check_drive(cfg, traj, path):
    """ValueError naming the row of a drive value beyond the drives' physical range."""
    r = cfg.jib_crane.drum_radius
    for column, scale, bound, what in (
            ("theta_rad", 1.0, ELEMENT_TILT_RAD, "a tilt of the element of 90 deg"),
            ("gamma_rad", 1.0, ELEMENT_TILT_RAD, "a tilt of the element of 90 deg"),
            ("theta_rate_rad_s", 1.0, ELEMENT_RATE_RAD_S, "a turn per second"),
            ("gamma_rate_rad_s", 1.0, ELEMENT_RATE_RAD_S, "a turn per second"),
            ("drum_angle_rad", r, ROPE_M, f"{ROPE_M:g} m of rope (drum_radius x drum_angle_rad)"),
            ("drum_speed_rad_s", r, ROPE_SPEED_M_S, f"a rope speed of {ROPE_SPEED_M_S:g} m/s")):
        past = scale * np.abs(traj[column]) > bound
        if np.any(past):
            row = int(np.argmax(past))
            raise ValueError(f"{path}:{row + 2}: {column} {traj[column][row]:.4g} is beyond {what}: not a drive "
                             "of this crane")


def verify(cfg, traj, horizon):
    full = FlexibleJibParameters.from_dict(cfg.full_model.model_dump())
    report, controlled, idle = replay(parameters(cfg), full, vessel_motion(cfg), traj, horizon)
    return report, (controlled, idle)


def format_report(report):
    lines = []
    for model in ("simplified", "full"):
        for case in ("idle", "controlled"):
            r = report[model].get(case)
            if r is None:
                continue
            lines.append(f"{model} model, drives {case}: load peak x/y/z "
                         f"{r['x_peak_m']:.3g} / {r['y_peak_m']:.3g} / {r['z_peak_m']:.3g} m, "
                         f"eta {r['eta_min']:.3f}..{r['eta_max']:.3f}")
    b = report["full"]["controlled"]
    lines.append(f"full model: jib tip dynamic deflection {b['peak_tip_deflection_dynamic_m'] * 1e3:.3g} mm, "
                 f"run {b['run_s']:.1f} s")
    return "\n".join(lines)


def plot(cfg, traj, runs, path):
    controlled, idle = runs
    plot_verify(path, traj, controlled, idle, cfg.name)
