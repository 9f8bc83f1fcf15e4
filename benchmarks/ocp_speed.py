"""Benchmark: how fast the offline OCPs solve, in a sea state and on long horizons.

    python -m benchmarks.ocp_speed [--quick] [--out-dir DIR]

Every case is one ``ocp solve FILE --no-plot`` in a fresh process, its build and solve
times taken from the result's statistics, its wall time and peak memory (the child's
maximum resident set) from the operating system. The cases of one group run in turn
(A B A B ...), so that the ones compared meet the same load. The files are shipped ones
with the keys below changed:
- the A-frame reference (problems/aframe_heave.yaml), with the NLP's derivatives
  assembled interval by interval (the default) and with CasADi's derivatives of the MX
  NLP; with ``solver.jit`` in a fresh cache (the first run compiles) and again (the
  later runs load the compiled code);
- the A-frame in a sea state (vessel.sea_state Hs 2.5 m, Tp 9 s, seed 1) over 60 s, the
  pulley's motion sampled per interval, with either derivatives, and once with the sea's
  sines carried symbolically; then 120, 300 and 600 s (1200, 3000 and 6000 intervals),
  the exponent b of total ~ N^b fitted over 600-6000 intervals, and 600 s with ``jit``
  from the cache the 60 s run filled (the interval is the same Function);
- the jib crane over 60 s (problems/jib_crane_aux.yaml) with its drive limits, and in
  the same sea state, each also with ``jit`` in a fresh cache and again.
The reel's optimal drive is timed by benchmarks/reel_optimal.py (its ``ocp solve`` runs
the whole report around it), the peer comparison by benchmarks/peers.py.
Writes <out-dir>/ocp_speed.{md,json} (``--quick``: no symbolic run, no 6000 intervals, no
jib crane; ocp_speed_quick.*).
"""
import contextlib
import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

from .harness import FreshRunError, arguments, environment, fresh_run, header_lines, load_average

ROOT = Path(__file__).resolve().parent.parent
SEA = {"sea_state": {"hs": 2.5, "tp": 9.0, "seed": 1}}
TARGETS = {"aframe_sea_60_s": 3.0, "aframe_sea_6000_s": 60.0, "exponent": 1.2, "jib_60_s": 10.0,
           "jib_sea_60_s": 15.0, "reference_build_s": 2.0}
SEA_RUN = "A-frame, sea state, 60 s (600 intervals)"


def problem(name, **changes):
    data = yaml.safe_load((ROOT / "problems" / name).read_text())
    data.update(changes)
    return data


def aframe_sea(horizon_s):
    return problem("aframe_heave.yaml", horizon_s=horizon_s, vessel=SEA)


def jit(data):
    data = json.loads(json.dumps(data))
    data.setdefault("solver", {})["jit"] = True
    return data


def groups(quick):
    """[(repeats, [(name, problem dict, options of :func:`one`)])]: each group's cases in turn."""
    reference = problem("aframe_heave.yaml")
    out = [(3, [("A-frame reference", reference, {}),
                ("A-frame reference, CasADi's derivatives", reference, {"casadi_derivatives": True})]),
           (1, [("A-frame reference, jit, first run (empty cache)", jit(reference), {"cache": "reference"})]),
           (3, [("A-frame reference, jit, later run (cache filled)", jit(reference), {"cache": "reference"})]),
           (3, [(SEA_RUN, aframe_sea(60.0), {})] +
               ([] if quick else [("A-frame, sea state, 60 s, CasADi's derivatives", aframe_sea(60.0),
                                   {"casadi_derivatives": True})]))]
    if not quick:
        out.append((1, [("A-frame, sea state, 60 s, sines symbolic", aframe_sea(60.0), {"symbolic": True})]))
    for horizon in (120.0, 300.0) + (() if quick else (600.0,)):
        out.append((1, [(f"A-frame, sea state, {horizon:g} s ({int(horizon * 10)} intervals)", aframe_sea(horizon),
                         {})]))
    out.append((1, [("A-frame, sea state, 60 s, jit, first run (empty cache)", jit(aframe_sea(60.0)),
                     {"cache": "sea"})]))
    if not quick:
        out.append((1, [("A-frame, sea state, 600 s, jit (cache filled at 60 s)", jit(aframe_sea(600.0)),
                         {"cache": "sea"})]))
        out.append((1, [("jib crane, 60 s, drive limits", problem("jib_crane_aux.yaml", horizon_s=60.0), {})]))
        out.append((1, [("jib crane, sea state, 60 s, drive limits",
                         problem("jib_crane_aux.yaml", horizon_s=60.0, vessel=SEA), {})]))
        jib = problem("jib_crane_aux.yaml", horizon_s=60.0)
        out.append((1, [("jib crane, 60 s, drive limits, jit, first run (empty cache)", jit(jib), {"cache": "jib"})]))
        out.append((1, [("jib crane, 60 s, drive limits, jit, later run (cache filled)", jit(jib), {"cache": "jib"})]))
        out.append((1, [("jib crane, sea state, 60 s, drive limits, jit, first run (empty cache)",
                         jit(problem("jib_crane_aux.yaml", horizon_s=60.0, vessel=SEA)), {"cache": "jib_sea"})]))
        out.append((1, [("jib crane, sea state, 60 s, drive limits, jit, later run (cache filled)",
                         jit(problem("jib_crane_aux.yaml", horizon_s=60.0, vessel=SEA)), {"cache": "jib_sea"})]))
    return out


def one(path, symbolic=False, casadi_derivatives=False):
    """Build and solve one problem file as ``ocp solve`` does: its figures. ``symbolic``:
    the sea's sines carried in the model; ``casadi_derivatives``: CasADi's derivatives of
    the MX NLP instead of the intervals' own."""
    from offshore_ocp.cli import solver_options
    from offshore_ocp.devices import device_of
    from offshore_ocp.io.config import load_config
    from offshore_ocp.ocp.multiple_shooting import MultipleShooting
    MultipleShooting.interval_derivatives = not casadi_derivatives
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


def fresh(data, options, caches):
    """One case in a fresh interpreter; its figures and peak resident memory (MB)."""
    env = {"OFFSHORE_OCP_CACHE": caches[options["cache"]]} if "cache" in options else None
    flags = [f"--{k.replace('_', '-')}" for k in ("symbolic", "casadi_derivatives") if options.get(k)]
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "problem.yaml"
        path.write_text(yaml.safe_dump(data))
        try:
            figures = fresh_run("ocp_speed", ["--one", path, *flags], env=env)[0]
        except FreshRunError as err:
            return {"error": str(err)}
    figures["peak_memory_mb"] = figures.pop("peak_memory_kb") / 1024.0    # Linux: ru_maxrss in kB
    return figures


def exponent(rows):
    """b of total_s ~ N^b over the A-frame's sampled sea-state runs (least squares in log-log)."""
    sea = [r for r in rows if r["name"] == SEA_RUN or (r["name"].startswith("A-frame, sea state, ")
                                                        and r["name"].endswith("intervals)"))]
    sea = [r for r in sea if "error" not in r]
    if len(sea) < 2:
        return None
    n, t = np.log([r["intervals"] for r in sea]), np.log([r["total_s"] for r in sea])
    return float(np.polyfit(n, t, 1)[0])


def summarised(name, runs):
    ok = [r for r in runs if "error" not in r]
    if not ok:
        return {"name": name, "error": runs[0]["error"], "runs": runs}
    return {"name": name, **{k: float(np.median([r[k] for r in ok])) for k in
                             ("build_s", "solve_s", "total_s", "peak_memory_mb")},
            **{k: ok[0][k] for k in ("objective", "status", "iterations", "intervals")}, "runs": runs}


def run_groups(quick):
    rows = []
    with contextlib.ExitStack() as stack:
        caches = {name: stack.enter_context(tempfile.TemporaryDirectory())
                  for name in ("reference", "sea", "jib", "jib_sea")}
        for repeats, cases in groups(quick):
            runs = {name: [] for name, _, _ in cases}
            for _ in range(repeats):
                for name, data, options in cases:
                    runs[name].append(fresh(data, options, caches))
            for name, _, _ in cases:
                rows.append(summarised(name, runs[name]))
                report(rows[-1])
    return rows


def report(row):
    if "error" in row:
        print(f"{row['name']}: FAILED: {row['error']}", file=sys.stderr, flush=True)
        return
    print(f"{row['name']}: build {row['build_s']:.2f} s, solve {row['solve_s']:.2f} s, total {row['total_s']:.2f} s, "
          f"{row['iterations']} iterations, {row['peak_memory_mb']:.0f} MB", file=sys.stderr, flush=True)


def main():
    if "--one" in sys.argv:
        import resource
        figures = one(sys.argv[sys.argv.index("--one") + 1], "--symbolic" in sys.argv,
                      "--casadi-derivatives" in sys.argv)
        figures["peak_memory_kb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        print(json.dumps(figures))
        return
    args, command = arguments("ocp_speed.py", __doc__, "the shorter cases only")
    load0, start = load_average(), time.perf_counter()
    rows = run_groups(args.quick)
    total = time.perf_counter() - start
    env = environment(command, load0, load_average())
    write(args, env, rows, exponent(rows), total)


def verdict(value, target):
    return "met" if value is not None and value <= target else "MISSED"


def table(rows):
    lines = ["| case | intervals | objective | status | iterations | build [s] | solve [s] | total [s] | "
             "peak memory [MB] |", "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if "error" in r:
            lines.append(f"| {r['name']} | | | FAILED: {r['error']} | | | | | |")
            continue
        lines.append(f"| {r['name']} | {r['intervals']} | {r['objective']:.6g} | {r['status']} | {r['iterations']} | "
                     f"{r['build_s']:.2f} | {r['solve_s']:.2f} | {r['total_s']:.2f} | {r['peak_memory_mb']:.0f} |")
    return lines


def checks(rows, b):
    by = {r["name"]: r for r in rows if "error" not in r}

    def figure(name, key="total_s"):
        return by[name][key] if name in by else None
    return [("A-frame 60 s in a sea state, build + solve", figure(SEA_RUN), TARGETS["aframe_sea_60_s"], "s"),
            ("A-frame 6000 intervals in a sea state", figure("A-frame, sea state, 600 s (6000 intervals)"),
             TARGETS["aframe_sea_6000_s"], "s"),
            ("growth exponent over 600-6000 intervals", b, TARGETS["exponent"], ""),
            ("jib crane 60 s with limits", figure("jib crane, 60 s, drive limits"), TARGETS["jib_60_s"], "s"),
            ("jib crane 60 s in a sea state", figure("jib crane, sea state, 60 s, drive limits"),
             TARGETS["jib_sea_60_s"], "s"),
            ("A-frame reference build", figure("A-frame reference", "build_s"), TARGETS["reference_build_s"], "s")]


def write(args, env, rows, b, total):
    from offshore_ocp.io.results import write_json
    out = Path(args.out_dir) / ("ocp_speed_quick" if args.quick else "ocp_speed")
    out.parent.mkdir(parents=True, exist_ok=True)
    write_json(out.with_suffix(".json"), {"environment": env, "targets": TARGETS, "exponent": b, "cases": rows})
    lines = ["# Offline OCPs: solve times in a sea state and on long horizons", ""] + header_lines(env, total) + [
        "", "Each case one `ocp solve` in a fresh process (medians where repeated; the cases of a group in turn); "
        "build: the problem file to the solver ready; total: the process's work end to end; memory: its peak "
        "resident set.", ""] + table(rows)
    lines += ["", "Targets:", ""]
    for label, value, target, unit in checks(rows, b):
        shown = "not run" if value is None else f"{value:.2f}{' ' + unit if unit else ''}"
        lines.append(f"- {label}: {shown} (target <= {target:g}{' ' + unit if unit else ''}: "
                     f"{verdict(value, target) if value is not None else 'not run'})")
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print(f"wrote {out}.md/.json ({total:.0f} s)", file=sys.stderr)


if __name__ == "__main__":
    main()
