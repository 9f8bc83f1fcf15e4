"""Benchmark: wall time of a 60 s full RFEM A-frame run, and how it grows with n.

    python -m benchmarks.rfem_aframe [--quick] [--out-dir DIR]

For n = 5, 10, 20 spring-damping elements per beam (three beams), replays the idle drum
on the reference A-frame of problems/aframe_heave.yaml (its ``full_model:`` block) for
60 s with the constrained Newmark rule, 3 repeats each, and reports the median wall time
of the simulation (model build timed apart), the number of generalised coordinates, the
frame's first natural frequencies, the fixed-point iterations per step and the growth
exponent of time in n. Also measures the drift controls (none / Baumgarte / projection):
their constraint violation and time at n = 10. Target: under 20 s for n = 10.
Writes benchmarks/results/rfem_aframe.md and .json.
"""
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np
import yaml
from tqdm import tqdm

from offshore_ocp.devices.aframe.full_model import full_aframe_from_config
from offshore_ocp.devices.aframe.problem import vessel_motion
from offshore_ocp.io.config import parse_config

from .harness import arguments, environment, header_lines, load_average, write_markdown

ROOT = Path(__file__).resolve().parent.parent
TARGET_S = 20.0


def config(n, drift="projection"):
    data = yaml.safe_load((ROOT / "problems/aframe_heave.yaml").read_text())
    data["full_model"].update(elements_per_beam=n, drift_control=drift)
    return parse_config(data)


def idle(t):
    return np.zeros_like(t), np.zeros_like(t)


def run(n, horizon, repeats, drift="projection"):
    cfg = config(n, drift)
    builds, walls, out, frame = [], [], None, None
    for _ in range(repeats):
        t0 = time.perf_counter()
        frame = full_aframe_from_config(cfg)
        builds.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        out = frame.simulate(vessel_motion(cfg), idle, horizon, cfg.full_model.time_step_s,
                             drift, cfg.full_model.baumgarte_rate)
        walls.append(time.perf_counter() - t0)
    return {"n": n, "drift_control": drift, "generalised_coordinates": frame.n + 1,
            "build_s": statistics.median(builds), "wall_s": statistics.median(walls),
            "wall_all_s": walls, "steps": int(round(horizon / cfg.full_model.time_step_s)),
            "mean_iterations": out["mean_iterations"],
            "frequencies_hz": frame.natural_frequencies_hz(4).tolist(),
            "max_constraint_violation_m": float(out["constraint_position"].max()),
            "max_constraint_velocity_m_s": float(out["constraint_velocity"].max()),
            "load_z_end_m": float(out["load_z"][-1])}


def main(argv=None):
    args, command = arguments("rfem_aframe.py", __doc__, "10 s runs, 1 repeat, n = 5 and 10", argv)
    load0, start = load_average(), time.perf_counter()
    horizon, repeats, ns = (10.0, 1, (5, 10)) if args.quick else (60.0, 3, (5, 10, 20))
    cases = [(n, "projection") for n in ns] + [(10, d) for d in ("none", "baumgarte")]
    rows = []
    for n, drift in tqdm(cases, disable=not sys.stderr.isatty(), desc="RFEM runs"):
        rows.append(run(n, horizon, repeats, drift))
    main_rows = [r for r in rows if r["drift_control"] == "projection"]
    logn = np.log([r["n"] for r in main_rows])
    logt = np.log([r["wall_s"] for r in main_rows])
    exponent = float(np.polyfit(logn, logt, 1)[0])
    n10 = next(r for r in main_rows if r["n"] == 10)
    met = n10["wall_s"] < TARGET_S
    env = environment(command, load0, load_average())

    lines = [
        "# Full RFEM A-frame: 60 s run time against elements per beam" if not args.quick
        else "# Full RFEM A-frame (quick: 10 s runs)",
        "",
        *header_lines(env, time.perf_counter() - start),
        f"- scenario: problems/aframe_heave.yaml, idle drum, {horizon:g} s, Newmark step 5 ms, "
        f"median of {repeats} repeats (in-process wall time, build timed apart)",
        "",
        "| n per beam | drift control | coordinates | steps | build (s) | simulate (s, median) | "
        "fixed-point its/step | first frame modes (Hz) | max \\|D^T q\\| (m) | max \\|D^T q'\\| (m/s) |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        f = ", ".join(f"{v:.2f}" for v in r["frequencies_hz"])
        lines.append(f"| {r['n']} | {r['drift_control']} | {r['generalised_coordinates']} | {r['steps']} | "
                     f"{r['build_s']:.2f} | {r['wall_s']:.2f} | {r['mean_iterations']:.1f} | {f} | "
                     f"{r['max_constraint_violation_m']:.1e} | {r['max_constraint_velocity_m_s']:.1e} |")
    lines += [
        "",
        f"Run time grows as n^{exponent:.2f} over n = {', '.join(str(r['n']) for r in main_rows)}.",
        "",
        f"**Target: under {TARGET_S:g} s for n = 10 -- {'MET' if met else 'MISSED'}** "
        f"(median {n10['wall_s']:.2f} s{'' if not args.quick else ' for a 10 s run'}).",
    ]
    stem = Path(args.out_dir) / ("rfem_aframe_quick" if args.quick else "rfem_aframe")
    write_markdown(stem, lines)
    stem.with_suffix(".json").write_text(json.dumps({"environment": env, "rows": rows, "growth_exponent": exponent,
                                                     "target_met": met}, indent=2) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
