"""``ocp verify`` for the jib crane: replay the drives on the basic (flexible-jib) model.

The document's Figs. 10.20-10.23: x, y, z of the load and the dynamic coefficient eta,
idle vs controlled, on the basic model (Table 10.1), with the simplified model's own
trajectories beside them.
"""
from ...motion.vessel import vessel_motion
from .full_model_parameters import FlexibleJibParameters
from .problem import parameters
from .replay import plot_verify
from .replay import verify as replay

# what a trajectories.csv must hold to be replayed here
COLUMNS = ("t_s", "drum_angle_rad", "drum_speed_rad_s", "theta_rad", "theta_rate_rad_s",
                  "gamma_rad", "gamma_rate_rad_s", "load_x_m", "load_y_m", "load_z_m",
                  "dynamic_coefficient")


def verify(cfg, traj, horizon):
    full = FlexibleJibParameters.from_dict(cfg.full_model.model_dump())
    report, controlled, idle = replay(parameters(cfg), full, vessel_motion(cfg), traj, horizon)
    return report, (controlled, idle)


def format_report(report):
    lines = []
    for model in ("simplified", "basic"):
        for case in ("idle", "controlled"):
            r = report[model].get(case)
            if r is None:
                continue
            lines.append(f"{model} model, drives {case}: load peak x/y/z "
                         f"{r['x_peak_m']:.3g} / {r['y_peak_m']:.3g} / {r['z_peak_m']:.3g} m, "
                         f"eta {r['eta_min']:.3f}..{r['eta_max']:.3f}")
    b = report["basic"]["controlled"]
    lines.append(f"basic model: jib tip dynamic deflection {b['peak_tip_deflection_dynamic_m'] * 1e3:.3g} mm, "
                 f"run {b['run_s']:.1f} s")
    return "\n".join(lines)


def plot(cfg, traj, runs, path):
    controlled, idle = runs
    plot_verify(path, traj, controlled, idle, cfg.name)
