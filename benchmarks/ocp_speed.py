"""Benchmark: how fast the offline OCPs solve, in a sea state and on long horizons.

    python benchmarks/ocp_speed.py [--quick] [--out-dir DIR]

Every case is one ``ocp solve FILE --no-plot`` in a fresh process, its build and solve
times taken from the summary it writes, its wall time and peak memory (the child's
maximum resident set) from the operating system. The files are shipped ones with the
keys below changed:
- A-frame in a sea state (problems/aframe_heave.yaml with vessel.sea_state Hs 2.5 m,
  Tp 9 s, seed 1): 60 s as the file has it, the pulley's motion sampled per interval
  (3 runs, medians) and once with the sea's sines carried symbolically; then 120, 300
  and 600 s (1200, 3000 and 6000 intervals), and the exponent b of total ~ N^b fitted
  over 600-6000 intervals;
- the jib crane over 60 s with its drive limits (problems/jib_crane_aux.yaml, horizon
  60 s).
The reel's optimal drive is timed by benchmarks/reel_optimal.py (its ``ocp solve`` runs
the whole report around it).
Targets: A-frame 60 s in a sea state < 3 s build + solve; 6000 intervals < 60 s with
b <= 1.2; jib crane 60 s < 10 s.
Writes <out-dir>/ocp_speed.{md,json} (``--quick``: no symbolic run, no 6000 intervals, no
jib crane; ocp_speed_quick.*).
"""
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _environment import arguments, environment, header_lines, load_average  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
SEA = {"sea_state": {"hs": 2.5, "tp": 9.0, "seed": 1}}
TARGETS = {"aframe_sea_60_s": 3.0, "aframe_sea_6000_s": 60.0, "exponent": 1.2, "jib_60_s": 10.0}


def aframe_sea(horizon_s):
    data = yaml.safe_load((ROOT / "problems/aframe_heave.yaml").read_text())
    data.update(horizon_s=horizon_s, vessel=SEA)
    return data


def cases(quick):
    """(name, problem dict, repeats, options of :func:`one`)."""
    out = [("A-frame, sea state, 60 s (600 intervals)", aframe_sea(60.0), 3, {})]
    if not quick:
        out.append(("A-frame, sea state, 60 s, sines symbolic", aframe_sea(60.0), 1, {"symbolic": True}))
    for horizon in (120.0, 300.0) + (() if quick else (600.0,)):
        out.append((f"A-frame, sea state, {horizon:g} s ({int(horizon * 10)} intervals)", aframe_sea(horizon), 1, {}))
    if not quick:
        jib = yaml.safe_load((ROOT / "problems/jib_crane_aux.yaml").read_text())
        jib["horizon_s"] = 60.0
        out.append(("jib crane, 60 s, drive limits", jib, 1, {}))
    return out


def one(path, symbolic=False):
    """Build and solve one problem file as ``ocp solve`` does (the A-frame with its sea's
    sines symbolic on request): its figures."""
    from offshore_ocp.cli import solver_options
    from offshore_ocp.devices import device_of
    from offshore_ocp.io.config import load_config
    start = time.perf_counter()
    cfg = load_config(path)
    device = device_of(cfg)
    method = cfg.solver.method
    ocp = device.problem.build(cfg, method, sampled=False) if symbolic else device.problem.build(cfg, method)
    problem_s = time.perf_counter() - start
    result = device.problem.solve(cfg, ocp, method, solver_options(cfg, method, None))
    st = result.stats
    return {"objective": float(result.objective), "status": st["status"], "iterations": st["iterations"],
            "problem_s": problem_s, "build_s": problem_s + st["build_time_s"], "solve_s": st["solve_time_s"],
            "total_s": time.perf_counter() - start, "intervals": ocp.intervals}


def fresh(data, options):
    """One case in a fresh interpreter; its figures and peak resident memory (MB)."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "problem.yaml"
        path.write_text(yaml.safe_dump(data))
        argv = [sys.executable, __file__, "--one", str(path)] + (["--symbolic"] if options.get("symbolic") else [])
        proc = subprocess.run(argv, capture_output=True, text=True, cwd=ROOT)
        out, err = proc.stdout, proc.stderr
    if proc.returncode != 0:
        raise RuntimeError(err.strip().splitlines()[-1] if err.strip() else "failed")
    figures = json.loads(out.strip().splitlines()[-1])
    figures["peak_memory_mb"] = figures.pop("peak_memory_kb") / 1024.0    # Linux: ru_maxrss in kB
    return figures


def exponent(rows):
    """b of total_s ~ N^b over the A-frame's sea-state runs (least squares in log-log)."""
    sea = [r for r in rows if r["name"].startswith("A-frame, sea state") and "symbolic" not in r["name"]]
    if len(sea) < 2:
        return None
    n, t = np.log([r["intervals"] for r in sea]), np.log([r["total_s"] for r in sea])
    return float(np.polyfit(n, t, 1)[0])


def main():
    if "--one" in sys.argv:
        import resource
        figures = one(sys.argv[sys.argv.index("--one") + 1], "--symbolic" in sys.argv)
        figures["peak_memory_kb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        print(json.dumps(figures))
        return
    args, command = arguments("ocp_speed.py", __doc__, "the shorter cases only")
    load0, start = load_average(), time.perf_counter()
    rows = []
    for name, data, repeats, options in cases(args.quick):
        runs = [fresh(data, options) for _ in range(repeats)]
        row = {"name": name, **{k: float(np.median([r[k] for r in runs])) for k in
                                ("build_s", "solve_s", "total_s", "peak_memory_mb")},
               **{k: runs[0][k] for k in ("objective", "status", "iterations", "intervals")}, "runs": runs}
        rows.append(row)
        print(f"{name}: build {row['build_s']:.2f} s, solve {row['solve_s']:.2f} s, total {row['total_s']:.2f} s, "
              f"{row['iterations']} iterations, {row['peak_memory_mb']:.0f} MB", file=sys.stderr, flush=True)
    total = time.perf_counter() - start
    env = environment(command, load0, load_average())
    write(args, env, rows, exponent(rows), total)


def verdict(value, target):
    return "met" if value is not None and value <= target else "MISSED"


def write(args, env, rows, b, total):
    from offshore_ocp.io.results import write_json
    out = Path(args.out_dir) / ("ocp_speed_quick" if args.quick else "ocp_speed")
    out.parent.mkdir(parents=True, exist_ok=True)
    write_json(out.with_suffix(".json"), {"environment": env, "targets": TARGETS, "exponent": b, "cases": rows})
    lines = ["# Offline OCPs: solve times in a sea state and on long horizons", ""] + header_lines(env, total) + [
        "", "Each case one `ocp solve` in a fresh process (medians where repeated); build: the problem file to the "
        "solver ready; total: the process's work end to end; memory: its peak resident set.", "",
        "| case | intervals | objective | status | iterations | build [s] | solve [s] | total [s] | peak memory [MB] |",
        "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['name']} | {r['intervals']} | {r['objective']:.6g} | {r['status']} | {r['iterations']} | "
                     f"{r['build_s']:.2f} | {r['solve_s']:.2f} | {r['total_s']:.2f} | {r['peak_memory_mb']:.0f} |")
    by = {r["name"]: r for r in rows}

    def total_of(prefix):
        return next((r["total_s"] for name, r in by.items() if name.startswith(prefix)), None)
    checks = [("A-frame 60 s in a sea state", total_of("A-frame, sea state, 60 s (600"),
               TARGETS["aframe_sea_60_s"], "s"),
              ("A-frame 6000 intervals in a sea state", total_of("A-frame, sea state, 600 s"),
               TARGETS["aframe_sea_6000_s"], "s"),
              ("growth exponent over 600-6000 intervals", b, TARGETS["exponent"], ""),
              ("jib crane 60 s with limits", total_of("jib crane"), TARGETS["jib_60_s"], "s")]
    lines += ["", "Targets:", ""]
    for label, value, target, unit in checks:
        shown = "not run" if value is None else f"{value:.2f}{' ' + unit if unit else ''}"
        lines.append(f"- {label}: {shown} (target <= {target:g}{' ' + unit if unit else ''}: "
                     f"{verdict(value, target) if value is not None else 'not run'})")
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print(f"wrote {out}.md/.json ({total:.0f} s)", file=sys.stderr)


if __name__ == "__main__":
    main()
