"""``ocp verify`` for the jib crane: replay the drives on the basic (flexible-jib) model.

The document's Figs. 10.20-10.23: x, y, z of the load and the dynamic coefficient eta,
idle vs controlled, on the basic model (Table 10.1), with the simplified model's own
trajectories beside them.
"""
from ..rfem.flexible_jib_parameters import FlexibleJibParameters
from ..rfem.flexible_jib_replay import plot_verify, verify as replay
from .jib_crane import parameters
from .vessel import vessel_motion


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
