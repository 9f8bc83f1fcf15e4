"""A-frame heave compensation (section 10.2): problem file -> Ocp, summary, table, plot."""
from dataclasses import dataclass

import numpy as np

from ...analysis.statistics import half_peak_to_peak
from ...motion.sampled_pulley import SampledPulleyMotion, sampled_values
from ...motion.vessel import vessel_motion
from ...ocp import HarmonicDrive, Ocp, SplineDrive
from .model import AFrameParameters, aframe_model


@dataclass(frozen=True)
class AFrameSetup:
    """What an A-frame Ocp was built from."""

    config: object              # the validated problem file (AFrameProblem)
    parameters: AFrameParameters
    target_depth: float         # load depth the objective holds, m (z up)

    @property
    def name(self):
        return self.config.name


def wave_frequencies(cfg):
    """Distinct motion frequencies, largest translation amplitude first (the peak
    frequency of a sea state)."""
    if cfg.vessel.sea_state is not None:
        return [2 * np.pi / cfg.vessel.sea_state.tp]
    terms = []
    for dof in ("heave", "surge", "sway", "roll", "pitch", "yaw"):
        terms += [(abs(h.amplitude_si()), h.omega) for h in getattr(cfg.vessel.motion, dof)]
    out = []
    for _, w in sorted(terms, key=lambda a: -a[0]):
        if all(abs(w - o) > 1e-9 for o in out):
            out.append(w)
    return out or [2 * np.pi / 10.0]


def parameters(cfg):
    a = cfg.aframe
    return AFrameParameters(pulley=tuple(a.pulley), drum_centre=tuple(a.drum_centre),
                            drum_radius=a.drum_radius, rope_EA=a.rope.EA, rope_damping=a.rope.damping,
                            load_mass=a.load.mass, load_start=tuple(a.load.start))


def drive_for(cfg, ocp, method):
    """The drum drive representation for this method (None: piecewise-constant acceleration)."""
    kind, spline, harmonic = cfg.drive.kind, cfg.drive.spline, cfg.drive.harmonic
    if method == "nelder-mead" and kind == "piecewise_constant":
        nm = cfg.solver.nelder_mead
        kind, spline, harmonic = nm.drive, nm.spline, nm.harmonic
    if kind == "spline":
        if ocp.intervals % (spline.nodes - 1):
            raise ValueError(f"drive.spline.nodes: {spline.nodes - 1} spline segments must divide "
                             f"the {ocp.intervals} shooting intervals")
        start = "clamped" if cfg.limits.drum_starts_at_rest else spline.start
        return SplineDrive(np.linspace(0.0, ocp.horizon, spline.nodes), ocp.grid, order=2,
                           start=start, end=spline.end, anchor=0.0, scale=0.5)
    if kind == "harmonic":
        return HarmonicDrive(harmonic.harmonics, ocp.intervals, order=2, omegas=wave_frequencies(cfg),
                             amplitude_guess=harmonic.amplitude_guess, anchor=0.0, amplitude_scale=0.5)
    return None


def build(cfg, method, sampled=None):
    """The A-frame's Ocp. ``sampled`` (None: when the file has a sea state): the pulley's
    motion as numbers per interval (``motion/sampled_pulley.py``), not as symbolic sines."""
    params = parameters(cfg)
    sampled = cfg.vessel.sea_state is not None if sampled is None else sampled
    motion = vessel_motion(cfg)
    if sampled:
        model = aframe_model(params, SampledPulleyMotion(params.pulley, cfg.horizon_s / cfg.intervals))
    else:
        model = aframe_model(params, motion)
    ocp = Ocp(model, cfg.horizon_s, cfg.intervals, cfg.steps_per_interval)
    if sampled:
        ocp.sample_parameters(sampled_values(motion, params.pulley, ocp.grid))
    depth_error = ocp.y["load_z"] - cfg.target_depth
    if cfg.objective.kind == "omega1":
        ocp.minimize_integral(depth_error**2, name="omega1")                       # (10.37.1)
    else:
        ocp.minimize_peak(depth_error, name="omega2")                              # (10.37.2)
        ocp.minimize_integral(depth_error**2, weight=cfg.objective.omega1_weight_in_omega2,
                              name="omega1_regularisation")
    if cfg.objective.drive_acceleration_weight:
        ocp.minimize_integral(ocp.y["rope_acceleration"]**2,
                              weight=cfg.objective.drive_acceleration_weight, name="drive_acceleration")
    lim, r = cfg.limits, params.drum_radius
    if lim.rope_speed is not None:
        ocp.bound(ocp.x["drum_speed"], -lim.rope_speed / r, lim.rope_speed / r, name="rope_speed",
                  scale=lim.rope_speed / r)
    if lim.rope_acceleration is not None:
        ocp.bound(ocp.u["drum_acceleration"], -lim.rope_acceleration / r, lim.rope_acceleration / r,
                  name="rope_acceleration", scale=lim.rope_acceleration / r)
    if lim.min_rope_tension is not None:
        ocp.bound(ocp.y["rope_tension_raw"], lim.min_rope_tension, None, name="rope_tension",
                  scale=params.load_mass * params.gravity)
    ocp.initial_state(free=() if lim.drum_starts_at_rest else ("drum_speed",))
    drive = drive_for(cfg, ocp, method)
    if drive is not None:
        ocp.set_drive("drum_acceleration", drive)
    ocp.setup = AFrameSetup(cfg, params, cfg.target_depth)
    return ocp




def solve(cfg, ocp, method, options):
    """The A-frame needs no more than the Ocp's own solve."""
    return ocp.solve(method=method, **options)


def omegas(ocp, result):
    """Omega1 (10.37.1) by the trapezoidal rule on the integration grid, and Omega2 (10.37.2)."""
    e = result.y["load_z"] - ocp.setup.target_depth
    return float(np.trapezoid(e**2, result.t)), float(np.abs(e).max())


def summary(ocp, result, idle):
    r = ocp.setup.parameters.drum_radius
    omega1, omega2 = omegas(ocp, result)
    idle1, idle2 = omegas(ocp, idle)
    y = result.y
    return {
        "objective": float(result.objective),
        "objective_name": ocp.setup.config.objective.kind,
        "omega1_m2s": omega1, "omega2_m": omega2,
        "idle_omega1_m2s": idle1, "idle_omega2_m": idle2,
        "idle_amplitude_m": half_peak_to_peak(idle.t, idle.y["load_z"], ocp.horizon),
        "residual_amplitude_m": half_peak_to_peak(result.t, y["load_z"], ocp.horizon),
        "peak_rope_speed_m_s": float(np.abs(y["rope_speed"]).max()),
        "peak_rope_acceleration_m_s2": float(np.abs(y["rope_acceleration"]).max()),
        "peak_drum_angle_rad": float(np.abs(y["drum_angle"]).max()),
        "peak_rope_tension_N": float(y["rope_tension"].max()),
        "min_rope_tension_N": float(y["rope_tension_raw"].min()),
        "drum_radius_m": r,
    }


def trajectory_table(ocp, result, idle):
    y = result.y
    return {
        "t_s": result.t,
        "load_x_m": y["load_x"], "load_y_m": y["load_y"], "load_z_m": y["load_z"],
        "rope_tension_N": y["rope_tension"],
        "drum_angle_rad": y["drum_angle"], "drum_speed_rad_s": y["drum_speed"],
        "drum_acceleration_rad_s2": y["drum_acceleration"],
        "rope_speed_m_s": y["rope_speed"], "pulley_z_m": y["pulley_z"],
        "idle_load_z_m": idle.y["load_z"],
    }


def plot(ocp, result, idle, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    h = ocp.setup.target_depth
    ax[0].plot(idle.t, idle.y["load_z"] - h, color="0.6", label="drum idle")
    ax[0].plot(result.t, result.y["load_z"] - h, color="C0", label="optimised drum drive")
    ax[0].set_ylabel("load depth error z_L - h [m]")
    ax[0].legend(loc="upper right")
    ax[0].set_title(ocp.setup.name or "A-frame heave compensation")
    ax[1].plot(result.t, result.y["rope_speed"], label="rope speed r_H phi' [m/s]")
    ax[1].plot(result.t, result.y["rope_acceleration"], label="rope acceleration r_H phi'' [m/s^2]")
    ax[1].plot(result.t, result.y["drum_angle"], label="drum angle phi_H [rad]")
    ax[1].set_ylabel("drum drive")
    ax[1].legend(loc="upper right", fontsize=8)
    ax[2].plot(idle.t, idle.y["rope_tension"] / 1e3, color="0.6", label="drum idle")
    ax[2].plot(result.t, result.y["rope_tension"] / 1e3, color="C3", label="optimised")
    ax[2].set_ylabel("rope tension [kN]")
    ax[2].set_xlabel("t [s]")
    ax[2].legend(loc="upper right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def format_summary(s):
    return "\n".join([
        f"objective ({s['objective_name']}): {s['objective']:.6g}",
        f"load amplitude over the second half: idle {s['idle_amplitude_m']:.4g} m -> "
        f"{s['residual_amplitude_m']:.3g} m",
        f"drive peaks: rope speed {s['peak_rope_speed_m_s']:.3g} m/s, rope acceleration "
        f"{s['peak_rope_acceleration_m_s2']:.3g} m/s^2, tension {s['peak_rope_tension_N'] / 1e3:.4g} kN",
    ])
