"""Operability case speed: one case per device and controller, run by the compiled loop
engine (mapaccum) and stepped from Python, at 120 s and 1200 s.

The cases: problems/aframe_operability.yaml's and problems/jib_crane_operability.yaml's
set-ups with the MPC as sqp-rti (hpipm) and the multistep predictor, Hs 2 m, Tp 9 s, head
seas, seed 1, the file's plant, noise and delay. Modes, run in turn (A B A B) in this one
process:

- ``compiled``: ``operability.run_cases`` as a study's worker runs it (the MPC's phases
  as C from the compile cache, the period Function mapaccum-ed over the run);
- ``stepped``: the MPC as ``ocp simulate`` runs it, period by period from Python
  (``operability.python_loop_case``), for the MPC only.

Each figure is the wall time of the whole case (sea synthesis, MRU record, predictions,
the loop, statistics), after a first untimed run that builds the loop (what a worker
pays once per controller and duration). Targets: an MPC case of 1200 s in <= 10 s (the
A-frame), <= 20 s (the jib crane). The figure beside the times is the A-frame's efficiency
[%] and the jib crane's RMS 3D load error [m].
"""
import os

# one BLAS thread, as a study's workers run (set before numpy loads: the predictor's fits
# are small, and a threaded BLAS on a busy machine spins)
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import json
import statistics
import time
from functools import partial
from pathlib import Path

from offshore_ocp.analysis.cases import Case
from offshore_ocp.devices.aframe import operability as aframe
from offshore_ocp.devices.jib_crane import operability as jib_crane
from offshore_ocp.io.config import load_config

from .harness import arguments, environment, header_lines, load_average

ROOT = Path(__file__).resolve().parent.parent
#: device -> (problem file, its operability module, the figure of merit, the 1200 s MPC target [s])
DEVICES = {"aframe": ("aframe_operability.yaml", aframe, "efficiency_pct", 10.0),
           "jib_crane": ("jib_crane_operability.yaml", jib_crane, "rms_load_error_3d_m", 20.0)}


def config(device):
    cfg = load_config(ROOT / "problems" / DEVICES[device][0])
    mpc = cfg.closed_loop.mpc.model_copy(update={"solver": "sqp-rti", "predictor": "multistep"})
    return cfg.model_copy(update={"closed_loop": cfg.closed_loop.model_copy(update={"mpc": mpc})})


def with_duration(cfg, duration_s):
    return cfg.model_copy(update={"operability": cfg.operability.model_copy(update={"duration_s": duration_s})})


def timed(run):
    start = time.perf_counter()
    out = run()
    return time.perf_counter() - start, out


def modes(operability, controller):
    compiled = lambda cfg, case: operability.run_cases(cfg, [case])[0]
    stepped = lambda cfg, case: operability.python_loop_case(cfg, case)[0]
    return {"compiled": compiled, "stepped": stepped} if controller == "mpc" else {"compiled": compiled}


def measure(durations, repeats, stepped_repeats):
    rows = []
    for device, (_, operability, figure, _) in DEVICES.items():
        rows += measure_device(device, operability, figure, durations, repeats, stepped_repeats)
    return rows


def measure_device(device, operability, figure, durations, repeats, stepped_repeats):
    base, rows = config(device), []
    for duration in durations:
        cfg = with_duration(base, duration)
        for controller in ("idle", "pid", "mpc"):
            case = Case(controller, 180.0, 9.0, 2.0, 1)
            runs = modes(operability, controller)
            build_s, _ = timed(partial(runs["compiled"], cfg, case))
            times = {mode: [] for mode in runs}
            results = {}
            for i in range(repeats):
                for mode, run in runs.items():
                    if mode == "stepped" and i >= stepped_repeats:
                        continue
                    t, results[mode] = timed(partial(run, cfg, case))
                    times[mode].append(t)
            row = {"device": device, "duration_s": duration, "controller": controller, "first_run_s": build_s,
                   "times_s": times, "median_s": {m: statistics.median(v) for m, v in times.items()},
                   "figure": figure, "value": {m: r.get(figure) for m, r in results.items()}}
            rows.append(row)
            print(json.dumps(row), flush=True)
    return rows


def markdown(rows, env, total_s):
    lines = ["# Operability case speed: the loop engine compiled against stepped", "", *header_lines(env, total_s),
             "", __doc__.split("\n\n", 1)[1].strip(), "",
             "| device | duration [s] | controller | compiled, median [s] | stepped, median [s] "
             "| x real time (compiled) | first run [s] | figure (compiled / stepped) |",
             "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        med, val = r["median_s"], r["value"]
        stepped = f"{med['stepped']:.2f}" if "stepped" in med else "-"
        figures = " / ".join(f"{val[m]:.6g}" if val[m] is not None else "failed" for m in val)
        lines.append(f"| {r['device']} | {r['duration_s']:g} | {r['controller']} | {med['compiled']:.2f} | {stepped} | "
                     f"{r['duration_s'] / med['compiled']:.0f} | {r['first_run_s']:.1f} | {figures} |")
    lines.append("")
    for device, (*_, target) in DEVICES.items():
        for r in rows:
            if (r["device"], r["controller"], r["duration_s"]) == (device, "mpc", 1200.0):
                t = r["median_s"]["compiled"]
                lines.append(f"Target, {device}: an MPC case of 1200 s in <= {target:g} s: {t:.2f} s, "
                             f"{'met' if t <= target else 'MISSED'}.")
    return "\n".join(lines) + "\n"


def main(argv=None):
    args, command = arguments("operability_speed.py", __doc__, "120 s only, 1 repeat", argv)
    load_start, start = load_average(), time.perf_counter()
    durations = (120.0,) if args.quick else (120.0, 1200.0)
    rows = measure(durations, 1 if args.quick else 3, 1)
    env = environment(command, load_start, load_average())
    out = Path(args.out_dir)
    name = "operability_speed_quick" if args.quick else "operability_speed"
    (out / f"{name}.json").write_text(json.dumps({"environment": env, "rows": rows}, indent=2) + "\n")
    (out / f"{name}.md").write_text(markdown(rows, env, time.perf_counter() - start))


if __name__ == "__main__":
    main()
