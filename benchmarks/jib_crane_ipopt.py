"""Benchmark: multiple shooting + IPOPT on the jib crane with drive limits (beyond the document).

    python -m benchmarks.jib_crane_ipopt [--quick] [--out-dir DIR]

1. The reference limits of problems/jib_crane_aux.yaml (rope 2.5 m/s and 2.5 m/s^2, element
   angles +-30 deg, rates 20 deg/s, accelerations 20 deg/s^2, tension >= 10% m g), 20 s and
   60 s: goal (10.59), iterations, build and solve time (median of repeats), warm-started
   from the quasi-static IK. Target: goal below 1e-6 in under 30 s including the build (20 s).
2. A binding case: rope speed 1.5 m/s and element rates 8 deg/s, which the IK drives
   exceed. IPOPT honours the limits; the IK drives (and their 4-harmonic Fourier
   approximation, the document's initial guess) are run through the same rate-limited drive
   servos (devices/jib_crane/loop.py, open loop, nominal sea) to be executable at all, and
   their goal is compared with IPOPT's.
Writes benchmarks/results/jib_crane_ipopt.md and .json.
"""
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np
import yaml
from tqdm import tqdm

from offshore_ocp.devices import build_problem
from offshore_ocp.devices.jib_crane.drives import Feedforward
from offshore_ocp.devices.jib_crane.ik import ik_drive_functions
from offshore_ocp.devices.jib_crane.loop import JibCraneLoop
from offshore_ocp.devices.jib_crane.problem import solve, summary
from offshore_ocp.io.config import parse_config

from .harness import arguments, environment, header_lines, load_average, write_markdown

ROOT = Path(__file__).resolve().parent.parent
TARGET_GOAL, TARGET_TIME_S = 1e-6, 30.0


def config(horizon, **limits):
    data = yaml.safe_load((ROOT / "problems/jib_crane_aux.yaml").read_text())
    data["horizon_s"] = horizon
    data["limits"].update(limits)
    return parse_config(data)


def ipopt_run(cfg, repeats):
    rows = []
    for _ in range(repeats):
        ocp = build_problem(cfg, method="ipopt")
        t0 = time.perf_counter()
        res = solve(cfg, ocp, "ipopt", {"threads": 2})
        wall = time.perf_counter() - t0
        rows.append((res, wall, ocp))
    res, _, ocp = rows[-1]
    st = res.stats
    s = summary(ocp, res, ocp.simulate())
    return {"goal": float(res.objective), "status": st["status"], "iterations": st["iterations"],
            "build_s": statistics.median(r[0].stats["build_time_s"] for r in rows),
            "solve_s": statistics.median(r[0].stats["solve_time_s"] for r in rows),
            "wall_s": statistics.median(r[1] for r in rows), "repeats": repeats,
            "max_bound_violation": st["max_violation"], "peak_rope_speed_m_s": s["peak_rope_speed_m_s"],
            "peak_theta_rate_deg_s": s["peak_theta_rate_deg_s"],
            "peak_gamma_rate_deg_s": s["peak_gamma_rate_deg_s"]}


def servo_run(ocp, feedforward, horizon):
    """The feedforward executed open loop by servos that respect the drive limits; the
    start rates are clipped to the limits too (the load starts moving with the rope's end)."""
    loop = JibCraneLoop.from_ocp(ocp)
    x0 = loop.initial_state(feedforward)
    ix = loop.plant.x.index
    for angle, rate in (("drum_angle", "drum_speed"), ("theta", "theta_rate"), ("gamma", "gamma_rate")):
        lim = loop.limits[angle].rate
        x0[ix(rate)] = np.clip(x0[ix(rate)], -lim, lim)
    x0 = np.asarray(loop.plant.complete_initial[0](x0), dtype=float).ravel()
    run = loop.run(feedforward, "open-loop", horizon, x0=x0, windows=(horizon,))
    r = run.result
    goal = float(np.trapezoid(r.y["goal_integrand"], r.t))
    rope_speed = np.abs(r.x["drum_speed"]).max() * ocp.setup.parameters.drum_radius
    return {"goal": goal, "peak_rope_speed_m_s": float(rope_speed),
            "peak_theta_rate_deg_s": float(np.degrees(np.abs(r.x["theta_rate"]).max())),
            "peak_gamma_rate_deg_s": float(np.degrees(np.abs(r.x["gamma_rate"]).max()))}


def fourier_feedforward(ocp, ik, harmonics=4):
    from offshore_ocp.devices.jib_crane.ik_fourier import fourier_fits
    fits = fourier_fits(ocp.setup.parameters, ocp.setup.motion, harmonics)
    from offshore_ocp.drive_functions import PseudoHarmonic
    ph = PseudoHarmonic(harmonics)
    t = np.linspace(0.0, ocp.horizon, int(round(ocp.horizon / 0.005)) + 1)
    drives = {}
    for name in ("drum_angle", "theta", "gamma"):
        X = np.asarray(fits[name]["X"])
        drives[name] = (ph.evaluate(X, t), ph.evaluate(X, t, 1), ph.evaluate(X, t, 2))
    return Feedforward.from_samples(t, drives, source=f"Fourier, {harmonics} harmonics")


def main(argv=None):
    args, command = arguments("jib_crane_ipopt.py", __doc__, "20 s only, 1 repeat", argv)
    load0, start = load_average(), time.perf_counter()
    horizons = (20.0,) if args.quick else (20.0, 60.0)
    repeats = {20.0: 1 if args.quick else 3, 60.0: 1}
    rows, binding = {}, {}
    for h in tqdm(horizons, disable=not sys.stderr.isatty(), desc="reference limits"):
        rows[h] = ipopt_run(config(h), repeats[h])
    tight = {"rope_speed": 1.5, "element_rate_deg_s": 8.0}
    cfg = config(20.0, **tight)
    binding["ipopt"] = ipopt_run(cfg, 1)
    ocp = build_problem(cfg, method="ipopt")
    ik = ik_drive_functions(ocp)
    ik_run = ik.simulate(ocp)
    binding["ik_unlimited"] = {"goal": float(ik_run.objective),
                               "peak_rope_speed_m_s": float(np.abs(ik_run.x["drum_speed"]).max()
                                                            * ocp.setup.parameters.drum_radius),
                               "peak_theta_rate_deg_s": float(np.degrees(np.abs(ik_run.x["theta_rate"]).max())),
                               "peak_gamma_rate_deg_s": float(np.degrees(np.abs(ik_run.x["gamma_rate"]).max()))}
    binding["ik_through_limited_servos"] = servo_run(ocp, Feedforward.from_ik(ik), 20.0)
    try:
        binding["fourier4_through_limited_servos"] = servo_run(ocp, fourier_feedforward(ocp, ik), 20.0)
    except Exception as err:  # report, do not hide
        binding["fourier4_through_limited_servos"] = {"error": f"{type(err).__name__}: {err}"}

    r20 = rows[20.0]
    met = r20["goal"] < TARGET_GOAL and (r20["build_s"] + r20["solve_s"]) < TARGET_TIME_S
    env = environment(command, load0, load_average())
    lines = [
        "# Jib crane: multiple shooting + IPOPT with drive limits",
        "",
        *header_lines(env, time.perf_counter() - start),
        "- problem: problems/jib_crane_aux.yaml (base motion (10.57)), 0.05 s intervals, 2 RK4 steps each, "
        "warm start from the quasi-static IK, IPOPT tol 1e-8, 2 threads; times in-process",
        "",
        "## Reference limits",
        "",
        "| horizon (s) | goal (10.59) | status | iterations | build (s) | solve (s, median) | repeats | max bound "
        "violation |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for h, r in rows.items():
        lines.append(f"| {h:g} | {r['goal']:.3e} | {r['status']} | {r['iterations']} | {r['build_s']:.2f} | "
                     f"{r['solve_s']:.2f} | {r['repeats']} | {r['max_bound_violation']:.1e} |")
    lines += ["", f"**Target (20 s): goal < {TARGET_GOAL:g} in < {TARGET_TIME_S:g} s including the build -- "
              f"{'MET' if met else 'MISSED'}** (goal {r20['goal']:.2e}, build + solve "
              f"{r20['build_s'] + r20['solve_s']:.1f} s).", "",
              "## Binding limits: rope speed 1.5 m/s, element rates 8 deg/s (20 s)", "",
              "| drives | goal (10.59) | peak rope speed (m/s) | peak theta rate (deg/s) | peak gamma rate (deg/s) |",
              "|---|---|---|---|---|"]
    for name, label in (("ipopt", "IPOPT, limits in the OCP"),
                        ("ik_unlimited", "quasi-static IK, limits ignored (not executable)"),
                        ("ik_through_limited_servos", "quasi-static IK through the rate-limited servos"),
                        ("fourier4_through_limited_servos", "IK's 4-harmonic Fourier fit through the servos")):
        r = binding[name]
        if "error" in r:
            lines.append(f"| {label} | failed: {r['error']} | | | |")
            continue
        lines.append(f"| {label} | {r['goal']:.3e} | {r['peak_rope_speed_m_s']:.3g} | "
                     f"{r['peak_theta_rate_deg_s']:.3g} | {r['peak_gamma_rate_deg_s']:.3g} |")
    ik_goal = binding["ik_through_limited_servos"]["goal"]
    gain = ik_goal / binding["ipopt"]["goal"]
    lines += ["", f"With the limits binding, IPOPT's goal is {gain:.3g}x lower than the IK drives "
              "executed within the same limits.",
              "Without binding limits the quasi-static IK is already an exact solution of the "
              "simplified model (a load held still has no drag and no acceleration, so its static "
              "equilibrium is its dynamics), and the optimiser's gain there is only the start-up."]
    stem = Path(args.out_dir) / ("jib_crane_ipopt_quick" if args.quick else "jib_crane_ipopt")
    write_markdown(stem, lines)
    stem.with_suffix(".json").write_text(json.dumps({"environment": env,
                                                     "reference": {str(k): v for k, v in rows.items()},
                                                     "binding": binding, "target_met": met},
                                                    indent=2, default=str) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
