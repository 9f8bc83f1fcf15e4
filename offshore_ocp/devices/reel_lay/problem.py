"""Reel-lay drive (section 10.4): problem file -> reel + pipeline, closed loops, summary, plots.

``ocp solve`` on a reel-lay file runs the passive brake, the active drive (feedforward +
speed PI, the document's system) and the pure speed PI as compiled closed loops over the
horizon, and with ``solver.method: ipopt`` also the optimal drive moment
(:mod:`.reel_lay_optimal`). Its summary holds one block per case with (10.73), (10.74),
the drive's peak power and moment and the time at the limits.
"""
import dataclasses
from dataclasses import dataclass

import numpy as np

from .drive import ControllerKnowledge, SpeedGains
from .loop import ReelLoop
from .pipeline import Pipeline, PipeProperties, SeabedProperties, nominal_config
from .reel import DriveLimits, ReelLay, ReelProperties, lay_power

CASES = ("passive", "active", "velocity")



@dataclass(frozen=True)
class ReelLaySetup:
    """What a reel-lay Ocp was built from: the plant and the lay the optimal drive is posed on."""

    config: object              # the validated problem file (ReelLayProblem)
    lay: ReelLay                # the plant: the closed loops run on it and the drive is replayed on it
    model_lay: ReelLay          # the optimisation model's lay (smoothed seabed contact, or the plant)


def lay_from_config(cfg, contact_smoothing=None, swaying_components=0):
    """The :class:`~offshore_ocp.models.reel.ReelLay` a validated file describes;
    ``contact_smoothing`` [m] replaces the seabed contact's (the optimal drive's model);
    ``swaying_components`` K > 0 gives the model K swaying components (an irregular sea)."""
    p, sb, pl, r = cfg.pipe, cfg.seabed, cfg.pipeline, cfg.reel
    pipe = PipeProperties(outer_diameter=p.outer_diameter, wall=p.wall, youngs_modulus=p.youngs_modulus,
                          steel_density=p.steel_density, extra_mass_per_length=p.extra_mass_per_length,
                          Ca=p.added_mass_coefficient, Cd_n=p.drag_normal, Cd_t=p.drag_tangential,
                          damping_ratio=p.damping_ratio)
    seabed = SeabedProperties(depth=sb.depth, stiffness=sb.stiffness, damping=sb.damping,
                              friction=sb.friction)
    if contact_smoothing is not None:
        seabed = dataclasses.replace(seabed, smoothing=float(contact_smoothing))
    check_lay_physics(pipe, pl.top_tension_kN * 1e3, sb.depth - pl.tip_depth)
    config, _ = nominal_config(pl.segments, top_tension=pl.top_tension_kN * 1e3,
                               lying_length=pl.lying_length, top_z=-pl.tip_depth,
                               pipe=pipe, seabed=seabed)
    sw = cfg.vessel_swaying
    reel = ReelProperties(radius=r.radius, inertia=r.inertia, lay_speed=r.lay_speed_m_per_h / 3600.0,
                          amplitude_deg=sw.amplitude_deg, period=sw.period_s, ramp_s=sw.ramp_s,
                          tip_aft=cfg.ramp_tip.aft, tip_above=cfg.ramp_tip.above, brake=r.brake,
                          brake_slip_speed=r.brake_slip_speed)
    limits = DriveLimits(power=cfg.drive.power_kW * 1e3, force=cfg.drive.force_kN * 1e3,
                         reading=cfg.drive.reading)
    try:
        return ReelLay(reel, Pipeline(config), limits=limits, swaying_components=swaying_components)
    except (ValueError, RuntimeError, ArithmeticError) as err:     # the static shape is solved here
        raise ValueError(f"pipeline: the lay's static shape was not found for these pipe, seabed and pipeline "
                         f"keys ({str(err).splitlines()[0]})") from None


#: the largest axial strain at the top a lay is computed for: steel yields near 0.2 %
MAX_TOP_STRAIN = 0.01


def check_lay_physics(pipe, top_tension, height):
    """The lay the keys describe must exist: a pipe that sinks, a top tension that carries the
    suspended pipe and stretches it within reason. ValueError naming the keys otherwise."""
    w = pipe.submerged_weight
    if w <= 0:
        raise ValueError(f"pipe: the pipe floats (submerged weight {w:.0f} N/m): a thicker wall, denser steel or "
                         "extra_mass_per_length (pipe.outer_diameter, wall, steel_density)")
    if top_tension <= w * height:
        raise ValueError(f"pipeline.top_tension_kN: {top_tension / 1e3:g} kN cannot hold the suspended pipe: it "
                         f"must exceed the submerged weight times the height, {w * height / 1e3:.0f} kN")
    strain = top_tension / pipe.EA
    if strain > MAX_TOP_STRAIN:
        raise ValueError(f"pipeline.top_tension_kN: {top_tension / 1e3:g} kN stretches the pipe by "
                         f"{100 * strain:.1f} % (EA {pipe.EA:.3g} N from pipe.youngs_modulus and the section), "
                         f"more than {100 * MAX_TOP_STRAIN:g} %: far past steel's yield")


def loop_from_config(cfg, lay=None, t_end=None):
    """The file's closed loops over ``t_end`` [s] (default ``horizon_s``)."""
    c = cfg.controller
    gains = SpeedGains(bandwidth=c.bandwidth_rad_s, integral_ratio=c.integral_ratio,
                       payout_gain=c.payout_gain)
    return ReelLoop(lay or lay_from_config(cfg), t_end=cfg.horizon_s if t_end is None else t_end,
                    dt=1.0 / c.rate_hz, gains=gains, threads=cfg.solver.threads,
                    min_speed_ratio=c.min_speed_ratio)


def knowledge_from_config(cfg):
    k = cfg.controller.knowledge
    return ControllerKnowledge(k.inertia_factor, k.geometry_factor, k.delay_s)


def build(cfg, method):
    """The optimal-drive Ocp (built, not solved). It is posed on the lay with the smoothed
    seabed contact (``solver.contact_smoothing_m``, ``ocp.setup.model_lay``; the plant
    itself when that is null); the plant the closed loops run and the drive is replayed
    on is ``ocp.setup.lay``."""
    from .optimal import drive_ocp
    from .schema import check_optimal_grid
    if method == "ipopt":
        check_optimal_grid(cfg)
    lay = lay_from_config(cfg)
    smoothing = cfg.solver.contact_smoothing_m
    model_lay = lay if smoothing is None else lay_from_config(cfg, smoothing)
    sw = cfg.vessel_swaying
    ocp = drive_ocp(model_lay, sw.amplitude_deg, sw.period_s, cfg.horizon_s, cfg.intervals,
                    cfg.steps_per_interval)
    ocp.setup = ReelLaySetup(cfg, lay, model_lay)
    return ocp


def run_cases(cfg, lay, loop=None):
    """The passive, active and speed-PI runs on the file's sea: {case: ReelRun}."""
    loop = loop or loop_from_config(cfg, lay)
    sw = cfg.vessel_swaying
    sea = [(sw.amplitude_deg, sw.period_s)]
    knowledge = knowledge_from_config(cfg)
    runs = {"passive": loop.run("passive", sea)[0],
            "active": loop.run("active", sea, knowledge)[0],
            "velocity": loop.run("velocity", sea, knowledge)[0]}
    return runs, loop


def report(cfg, ocp, method):
    """What ``ocp solve`` writes for a reel-lay file: (summary, table, plot callable, success).
    ``ocp`` is the file's built optimal-drive problem (:func:`build`); its lay serves the
    closed loops too."""
    import time
    start = time.perf_counter()
    lay = ocp.setup.lay
    runs, loop = run_cases(cfg, lay)
    loop_time = time.perf_counter() - start
    summary = _header(cfg, lay)
    for name, run in runs.items():
        summary[name] = dict(run.metrics)
    summary["closed_loop"] = {"controller_rate_hz": cfg.controller.rate_hz, "rk4_substeps": loop.substeps,
                              "build_time_s": loop.build_time, "total_time_s": loop_time,
                              "knowledge": knowledge_from_config(cfg).describe()}
    p, a = summary["passive"], summary["active"]
    summary["force_reduction"] = p["delta_U_F_kN"] / a["delta_U_F_kN"] if a["delta_U_F_kN"] > 0 else None
    optimal = None
    success = True
    if method == "ipopt":
        from .optimal import solve_optimal
        optimal = solve_optimal(ocp, runs["active"], cfg)
        summary["optimal"] = optimal.summary
        success = optimal.success
    table = trajectory_table(runs, optimal)
    return summary, table, (lambda out: plot(cfg, runs, optimal, out)), success


def _header(cfg, lay):
    ss = lay.passive_steady_state()
    r = lay.reel
    return {"device": "reel_lay", "name": cfg.name, "horizon_s": cfg.horizon_s,
            "segments": lay.pipe.N, "nominal_tension_kN": lay.T0 / 1e3,
            "nominal_reel_speed_rad_s": lay.omega0,
            "lay_power_kW": lay_power(lay.T0, 3600.0 * r.lay_speed) / 1e3,
            "drive_power_kW": lay.limits.power / 1e3, "drive_force_kN": lay.limits.force / 1e3,
            "reading": lay.limits.reading, "brake": r.brake,
            "brake_moment_kNm": (ss["M_brake"] if lay.limits.reading == "brake+drive" else 0.0) / 1e3,
            "swaying": {"amplitude_deg": r.amplitude_deg, "period_s": r.period, "ramp_s": r.ramp_s},
            "tip_along_amplitude_m": abs(lay.tip_along(np.radians(r.amplitude_deg), 0.0, 0.0)[0])}


def trajectory_table(runs, optimal=None):
    a = runs["active"]
    table = {"t_s": a.t, "psi_rad": a.y["psi"]}
    for name, run in runs.items():
        table[f"{name}_tension_N"] = run.y["top_tension"]
        table[f"{name}_reel_speed_rad_s"] = run.y["reel_speed"]
        table[f"{name}_drive_moment_Nm"] = run.y["drive_moment"]
        table[f"{name}_drive_power_W"] = run.y["drive_power"]
    if optimal is not None:
        for key, values in optimal.on_grid(a.t).items():
            table[f"optimal_{key}"] = values
    return table


def plot(cfg, runs, optimal, path):
    """Fig. 10.36: reel speed and axial force, passive vs active (and the speed PI)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(3, 1, figsize=(10, 9), sharex=True)
    style = {"passive": ("0.55", "passive brake"), "active": ("C0", "active drive (feedforward + PI)"),
             "velocity": ("C3", "speed PI only")}
    for name, run in runs.items():
        colour, label = style[name]
        ax[0].plot(run.t, run.y["reel_speed"], color=colour, lw=1, label=label)
        ax[1].plot(run.t, run.y["top_tension"] / 1e3, color=colour, lw=1, label=label)
        if name != "passive":
            ax[2].plot(run.t, run.y["drive_moment"] / 1e3, color=colour, lw=1, label=label)
    if optimal is not None:
        grid = optimal.on_grid(runs["active"].t)
        ax[0].plot(runs["active"].t, grid["reel_speed_rad_s"], "k--", lw=1, label="optimal drive (IPOPT, replayed on "
                                                                                  "the plant)")
        ax[1].plot(runs["active"].t, grid["tension_N"] / 1e3, "k--", lw=1, label="optimal drive (IPOPT, replayed on "
                                                                                 "the plant)")
        ax[2].plot(runs["active"].t, grid["drive_moment_Nm"] / 1e3, "k--", lw=1, label="optimal drive (IPOPT, "
                                                                                       "replayed on the plant)")
    ax[0].set_ylabel("reel speed omega_E [rad/s]")
    ax[1].set_ylabel("axial force U_F [kN]")
    ax[2].set_ylabel("drive moment [kN m]")
    ax[2].set_xlabel("t [s]")
    sw = cfg.vessel_swaying
    name = cfg.name or f"Reel lay, A = {sw.amplitude_deg:g} deg, T = {sw.period_s:g} s"
    ax[0].set_title(f"{name} ({cfg.drive.reading}, {cfg.reel.brake} brake)")
    for a in ax:
        a.grid(alpha=0.3)
    ax[1].legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def format_summary(s):
    lines = [f"nominal: tension {s['nominal_tension_kN']:.0f} kN, reel {s['nominal_reel_speed_rad_s']:.4f} rad/s, "
             f"lay power {s['lay_power_kW']:.0f} kW (drive {s['drive_power_kW']:.0f} kW, {s['reading']})"]
    for name in CASES + ("optimal",):
        if name in s:
            b = s[name]
            lines.append(f"{name:>8}: delta omega_E {b['delta_omega_E_pct']:6.1f} %, delta U_F "
                         f"{b['delta_U_F_kN']:7.1f} kN, "
                         f"peak power {b['peak_power_kW']:5.0f} kW, peak moment {b['peak_moment_kNm']:6.0f} kN m, "
                         f"at limits {b['time_at_limits_s']:.1f} s")
    if s.get("force_reduction"):
        lines.append(f"dynamic force: passive / active = {s['force_reduction']:.2f}x")
    return "\n".join(lines)
