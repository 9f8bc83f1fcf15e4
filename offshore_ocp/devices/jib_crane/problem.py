"""Jib crane with the auxiliary system (section 10.3): problem file -> Ocp, solve, report.

Methods: ``ipopt`` (multiple shooting with drive limits, warm-started from the
quasi-static inverse kinematics), ``nelder-mead`` (the document's method: pseudo-harmonic
drive functions (10.60) started from the Fourier analysis of the IK drive functions), ``ik`` (the
quasi-static IK drive functions (10.53)-(10.56) simulated on the dynamic model).
"""
import math
from dataclasses import dataclass

import numpy as np

from ...analysis.statistics import half_peak_to_peak
from ...motion.sampled_dofs import SampledDofMotion, sampled_dof_values
from ...motion.vessel import vessel_motion
from ...ocp import Ocp
from .model import JibCraneParameters, jib_crane_model

DRIVE_STATES = ("drum_angle", "drum_speed", "theta", "theta_rate", "gamma", "gamma_rate")
RATE_STATES = ("drum_speed", "theta_rate", "gamma_rate")


@dataclass
class JibCraneSetup:
    """What a jib-crane Ocp was built from; ``ik_drive_functions`` is filled by the first IK solve."""

    parameters: JibCraneParameters
    motion: object                      # the vessel motion (VesselMotion)
    config: object = None               # the validated problem file, when there is one
    ik_drive_functions: object = None   # the quasi-static IK drive functions over the horizon (IkDriveFunctions)

    @property
    def name(self):
        return None if self.config is None else self.config.name


def parameters(cfg):
    j = cfg.jib_crane
    return JibCraneParameters(
        jib_length=j.jib_length, luffing_angle=math.radians(j.luffing_angle_deg),
        slewing_angle=math.radians(j.slewing_angle_deg), pedestal=tuple(j.pedestal),
        element_length=j.element_length, drum_radius=j.drum_radius, rope_EA=j.rope.EA,
        rope_damping_ratio=j.rope.damping_ratio, load_mass=j.load.mass, load_depth=j.load.depth,
        drag=j.drag)


def add_limits(ocp, cfg, params):
    """Realistic drive limits (multiple shooting); the document's method has none."""
    lim, r = cfg.limits, params.drum_radius
    if lim.rope_speed is not None:
        ocp.bound(ocp.x["drum_speed"], -lim.rope_speed / r, lim.rope_speed / r, name="rope_speed")
    if lim.rope_acceleration is not None:
        a = lim.rope_acceleration / r
        ocp.bound(ocp.u["drum_acceleration"], -a, a, name="rope_acceleration")
    for name, key in (("theta", "element_angle_deg"), ("gamma", "element_angle_deg"),
                      ("theta_rate", "element_rate_deg_s"), ("gamma_rate", "element_rate_deg_s")):
        value = getattr(lim, key)
        if value is not None:
            v = math.radians(value)
            ocp.bound(ocp.x[name], -v, v, name=f"{name}_limit")
    if lim.element_acceleration_deg_s2 is not None:
        v = math.radians(lim.element_acceleration_deg_s2)
        for name in ("theta_acceleration", "gamma_acceleration"):
            ocp.bound(ocp.u[name], -v, v, name=f"{name}_limit")
    if lim.min_tension_fraction is not None:
        weight = params.load_mass * params.gravity
        ocp.bound(ocp.y["rope_tension_raw"], lim.min_tension_fraction * weight, None,
                  name="rope_tension", scale=weight)


def sampled_ocp(cfg, params, motion):
    """The Ocp on the deck's six DOFs as numbers per interval (``motion/sampled_dofs.py``):
    the model built around the vessel's pose at t = 0, as for the motion of time."""
    grid = np.linspace(0.0, cfg.horizon_s, cfg.intervals + 1)
    sea = sampled_dof_values(motion, grid)
    model = jib_crane_model(params, SampledDofMotion(cfg.horizon_s / cfg.intervals, at_start=sea[:, 0]))
    ocp = Ocp(model, cfg.horizon_s, cfg.intervals, cfg.steps_per_interval)
    ocp.sample_parameters(sea)
    return ocp


def build(cfg, method, sampled=None):
    """The jib crane's Ocp. ``sampled`` (None: when the file has a sea state): the deck's
    motion as numbers per interval, not as symbolic sines; ``ocp.setup.motion`` is the exact
    motion either way (the IK and the full model take it)."""
    params = parameters(cfg)
    sampled = cfg.vessel.sea_state is not None if sampled is None else sampled
    motion = vessel_motion(cfg)
    if sampled:
        ocp = sampled_ocp(cfg, params, motion)
    else:
        ocp = Ocp(jib_crane_model(params, motion), cfg.horizon_s, cfg.intervals, cfg.steps_per_interval)
    ocp.minimize_integral(ocp.y["goal_integrand"], name="goal")                     # (10.59)
    if method in ("ipopt", "sqp"):
        add_limits(ocp, cfg, params)
    free = () if cfg.limits.drives_start_at_rest else RATE_STATES
    ocp.initial_state(free=free)
    ocp.setup = JibCraneSetup(params, motion, cfg)
    return ocp


def solve(cfg, ocp, method, options):
    """Solve by the method; returns a Result (stats say which drives were used)."""
    from .ik import ik_start, simulate_ik
    from .ik_fourier import nelder_mead_from_fourier
    if method == "ik":
        return simulate_ik(ocp)
    if method == "nelder-mead":
        return nelder_mead_from_fourier(cfg, ocp, **options)
    with ik_start(ocp) as guess:    # the guess starts at the IK's own drive rates
        return ocp.solve(method, initial_guess=guess, **options)


def summary(ocp, result, idle):
    T = ocp.horizon
    axes = ("load_x", "load_y", "load_z")
    res_amp = {a: half_peak_to_peak(result.t, result.y[a], T) for a in axes}
    idle_amp = {a: half_peak_to_peak(idle.t, idle.y[a], T) for a in axes}
    y = result.y
    r = ocp.setup.parameters.drum_radius
    return {
        "objective": float(result.objective), "objective_name": "omega (10.59)",
        "goal": float(np.trapezoid(y["goal_integrand"], result.t)),
        "idle_goal": float(np.trapezoid(idle.y["goal_integrand"], idle.t)),
        "idle_amplitude_m": max(idle_amp.values()),
        "residual_amplitude_m": max(res_amp.values()),
        "idle_amplitude_xyz_m": [idle_amp[a] for a in axes],
        "residual_amplitude_xyz_m": [res_amp[a] for a in axes],
        "dynamic_coefficient": {"idle_min": float(idle.y["dynamic_coefficient"].min()),
                                "idle_max": float(idle.y["dynamic_coefficient"].max()),
                                "controlled_min": float(y["dynamic_coefficient"].min()),
                                "controlled_max": float(y["dynamic_coefficient"].max())},
        "peak_rope_speed_m_s": float(np.abs(y["drum_speed"]).max() * r),
        "peak_rope_acceleration_m_s2": float(np.abs(y["drum_acceleration"]).max() * r),
        "peak_theta_deg": float(np.degrees(np.abs(y["theta"]).max())),
        "peak_gamma_deg": float(np.degrees(np.abs(y["gamma"]).max())),
        "peak_theta_rate_deg_s": float(np.degrees(np.abs(y["theta_rate"]).max())),
        "peak_gamma_rate_deg_s": float(np.degrees(np.abs(y["gamma_rate"]).max())),
        "peak_rope_tension_N": float(y["rope_tension"].max()),
        "min_rope_tension_N": float(y["rope_tension_raw"].min()),
    }


def trajectory_table(ocp, result, idle):
    y = result.y
    return {
        "t_s": result.t,
        "load_x_m": y["load_x"], "load_y_m": y["load_y"], "load_z_m": y["load_z"],
        "rope_tension_N": y["rope_tension"], "dynamic_coefficient": y["dynamic_coefficient"],
        "drum_angle_rad": y["drum_angle"], "drum_speed_rad_s": y["drum_speed"],
        "theta_rad": y["theta"], "theta_rate_rad_s": y["theta_rate"],
        "gamma_rad": y["gamma"], "gamma_rate_rad_s": y["gamma_rate"],
        "D_x_m": y["D_x"], "D_y_m": y["D_y"], "D_z_m": y["D_z"],
        "idle_load_x_m": idle.y["load_x"], "idle_load_y_m": idle.y["load_y"],
        "idle_load_z_m": idle.y["load_z"], "idle_dynamic_coefficient": idle.y["dynamic_coefficient"],
    }


def plot(ocp, result, idle, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    r0 = ocp.model.rest.r_L0
    fig, ax = plt.subplots(3, 2, figsize=(12, 8), sharex=True)
    for k, (name, label) in enumerate((("load_x", "x_L - x_L0 [m]"), ("load_y", "y_L - y_L0 [m]"),
                                       ("load_z", "z_L - z_L0 [m]"))):
        ax[k, 0].plot(idle.t, idle.y[name] - r0[k], color="0.6", label="drives idle")
        ax[k, 0].plot(result.t, result.y[name] - r0[k], color="C0", label="controlled")
        ax[k, 0].set_ylabel(label)
    ax[0, 0].legend(loc="upper right", fontsize=8)
    ax[0, 0].set_title(ocp.setup.name or "Jib crane with the auxiliary system")
    ax[0, 1].plot(result.t, result.y["drum_angle"], label="drum alpha [rad]")
    ax[0, 1].set_ylabel("drum")
    ax[1, 1].plot(result.t, np.degrees(result.y["theta"]), label="theta (radial)")
    ax[1, 1].plot(result.t, np.degrees(result.y["gamma"]), label="gamma (tangential)")
    ax[1, 1].set_ylabel("element angles [deg]")
    ax[1, 1].legend(loc="upper right", fontsize=8)
    ax[2, 1].plot(idle.t, idle.y["dynamic_coefficient"], color="0.6", label="idle")
    ax[2, 1].plot(result.t, result.y["dynamic_coefficient"], color="C3", label="controlled")
    ax[2, 1].set_ylabel("dynamic coefficient eta (10.58)")
    ax[2, 1].legend(loc="upper right", fontsize=8)
    for a in ax[2]:
        a.set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def format_summary(s):
    xyz = ", ".join(f"{v:.3g}" for v in s["residual_amplitude_xyz_m"])
    ixyz = ", ".join(f"{v:.3g}" for v in s["idle_amplitude_xyz_m"])
    eta = s["dynamic_coefficient"]
    return "\n".join([
        f"goal (10.59): {s['objective']:.6g} (drives idle: {s['idle_goal']:.4g})",
        f"load amplitude x, y, z over the second half: idle {ixyz} m -> {xyz} m",
        f"dynamic coefficient eta: idle {eta['idle_min']:.3f}..{eta['idle_max']:.3f}, "
        f"controlled {eta['controlled_min']:.3f}..{eta['controlled_max']:.3f}",
        f"drive peaks: rope speed {s['peak_rope_speed_m_s']:.3g} m/s, theta {s['peak_theta_deg']:.3g} deg "
        f"({s['peak_theta_rate_deg_s']:.3g} deg/s), gamma {s['peak_gamma_deg']:.3g} deg "
        f"({s['peak_gamma_rate_deg_s']:.3g} deg/s)",
    ])
