"""Benchmark: the A-frame's operability over 8 Hs x 9 Tp x 4 headings x 3 seeds x {idle, pid, mpc}.

    python -m benchmarks.operability_aframe [table|grid|speedup|report ...] [--out-dir DIR]

Phases (default all, in this order; each writes benchmarks/results/operability_aframe_<phase>.json
and the summary benchmarks/results/operability_aframe.md is rewritten from those there):

- table: problems/aframe_operability.yaml (bisect) on a local Dask cluster of 2 workers; its
  files (cases.csv, operability.json, operability.png, polar.png) in results/operability_aframe/;
- grid: the idle and PID columns again with ``search: grid`` (every cell): the same limiting Hs,
  and how many more cases that takes;
- speedup: a sub-study (every controller, Hs 2 and 4 m, Tp 9 s, headings 180 and 120 deg, 3 seeds,
  grid: 36 cases, 12 of them MPC) with 1 and with 2 workers, run 1 2 1 2: the wall time of the
  command and the speed-up (target >= 1.8x). The whole study on 1 worker would take hours.
"""
import shutil
import statistics
import tempfile
from pathlib import Path

from ._operability import ROOT, load_phases, phase_arguments, run_study, save_phase, study_lines, study_variant
from .harness import environment, header_lines, load_average, write_markdown

NAME = "operability_aframe"
PROBLEM = ROOT / "problems/aframe_operability.yaml"
PHASES = ("table", "grid", "speedup")
SPEEDUP_TARGET = 1.8


def table(results):
    out = Path(results) / NAME
    load0 = load_average()
    wall, s = run_study(PROBLEM, out, "--workers", "2", "--fresh")
    (out / "cases.jsonl").unlink(missing_ok=True)          # the store: kept by a user, not in the repository
    return {"wall_time_s": wall, "summary": {k: v for k, v in s.items() if k != "problem"},
            "environment": environment(f"python benchmarks/{NAME}.py table", load0, load_average())}


def grid(results, bisect):
    with tempfile.TemporaryDirectory() as tmp:
        path = study_variant(PROBLEM, Path(tmp), "grid", controllers=["idle", "pid"], search="grid")
        load0 = load_average()
        wall, s = run_study(path, Path(tmp) / "out", "--workers", "2")
    same = {c: s["limiting_hs_m"][c] == bisect["limiting_hs_m"][c] for c in ("idle", "pid")}
    return {"wall_time_s": wall, "grid_cases": s["cases_total"], "same_limiting_hs": same,
            "grid_limiting_hs_m": s["limiting_hs_m"],
            "environment": environment(f"python benchmarks/{NAME}.py grid", load0, load_average())}


def speedup(results):
    runs = []
    load0 = load_average()
    with tempfile.TemporaryDirectory() as tmp:
        path = study_variant(PROBLEM, Path(tmp), "sub", tp_s=[9.0], headings_deg=[180.0, 120.0],
                             hs_m=[2.0, 4.0], search="grid")
        for workers in ("1", "2", "1", "2"):
            out = Path(tmp) / f"w{workers}"
            wall, s = run_study(path, out, "--workers", workers, "--fresh", "--no-plot")
            runs.append({"workers": int(workers), "wall_time_s": wall, "study_wall_time_s": s["wall_time_s"],
                         "cases": s["cases_total"], "per_case_wall_time_s": s["per_case_wall_time_s"]})
            shutil.rmtree(out)
    one = sorted(r["wall_time_s"] for r in runs if r["workers"] == 1)
    two = sorted(r["wall_time_s"] for r in runs if r["workers"] == 2)
    ratio = [a / b for a, b in zip([r["wall_time_s"] for r in runs if r["workers"] == 1],
                                   [r["wall_time_s"] for r in runs if r["workers"] == 2])]
    return {"runs": runs, "speedup_per_pair": ratio, "speedup_median": statistics.median(ratio),
            "target": SPEEDUP_TARGET, "one_worker_s": one, "two_workers_s": two,
            "environment": environment(f"python benchmarks/{NAME}.py speedup", load0, load_average())}


def report(results):
    phases = load_phases(results, NAME, PHASES)
    lines = [f"# Operability of the A-frame heave compensation ({PROBLEM.relative_to(ROOT)})", ""]
    if "table" in phases:
        t = phases["table"]
        s = t["summary"]
        lines += header_lines(t["environment"], t["wall_time_s"]) + [""] + study_lines(s)
        lines += ["![Hs-Tp maps](operability_aframe/operability.png)", "",
                  "![limiting Hs against heading](operability_aframe/polar.png)", ""]
    if "grid" in phases:
        g = phases["grid"]
        lines += ["## bisect against grid (idle and PID columns)", "",
                  f"- grid: {g['grid_cases']} cases; bisect: {g['bisect_cases_idle_pid']} cases of idle and PID "
                  f"in the table's study -> {g['saving']:.2f}x fewer",
                  f"- the same limiting Hs in every column: {g['same_limiting_hs']}"]
        if "table" in phases:
            s = phases["table"]["summary"]
            per_controller = s["cases_of_the_full_grid"] // len(s["controllers"])
            lines += [f"- the whole study (bisect): {s['cases_total']} cases of the grid's "
                      f"{s['cases_of_the_full_grid']} ({s['cases_of_the_full_grid'] / s['cases_total']:.2f}x fewer); "
                      "per controller " + ", ".join(f"{c} {n} of {per_controller}"
                                                    for c, n in s["cases_by_controller"].items())
                      + " (the MPC's full grid was not run: at the measured cost per case it would take about "
                      f"{per_controller * s['per_case_wall_time_s']['mpc'] / 2 / 3600:.1f} h on 2 workers)"]
        lines += [""]
    if "speedup" in phases:
        p = phases["speedup"]
        met = "met" if p["speedup_median"] >= p["target"] else "NOT MET"
        lines += ["## 1 against 2 workers (a sub-study: every controller, Hs 2 and 4 m, Tp 9 s, headings 180 "
                  "and 120 deg, 3 seeds, grid: 36 cases, 12 of them MPC)", "",
                  f"- load average at start {p['environment']['load_average_1_5_15_min_at_start']}, at end "
                  f"{p['environment']['load_average_1_5_15_min_at_end']}",
                  "- wall time of the whole command (cluster start included), runs in the order 1 2 1 2: "
                  + ", ".join(f"{r['workers']} worker(s) {r['wall_time_s']:.1f} s" for r in p["runs"]),
                  f"- speed-up per pair {', '.join(f'{r:.2f}' for r in p['speedup_per_pair'])}; median "
                  f"{p['speedup_median']:.2f}x (target >= {p['target']}x: {met})",
                  "- per-case wall time (median, s): " + "; ".join(
                      f"{r['workers']} worker(s): " + ", ".join(f"{c} {v:.2f}" for c, v in
                                                                 r["per_case_wall_time_s"].items())
                      for r in p["runs"][:2]), ""]
    write_markdown(Path(results) / NAME, lines)


def main():
    args = phase_arguments(__doc__, PHASES)
    results = Path(args.out_dir)
    for phase in args.phases:
        if phase == "table":
            save_phase(results, NAME, "table", table(results))
        elif phase == "grid":
            t = load_phases(results, NAME, ["table"])["table"]["summary"]
            g = grid(results, t)
            g["bisect_cases_idle_pid"] = t["cases_by_controller"]["idle"] + t["cases_by_controller"]["pid"]
            g["saving"] = g["grid_cases"] / g["bisect_cases_idle_pid"]
            save_phase(results, NAME, "grid", g)
        elif phase == "speedup":
            save_phase(results, NAME, "speedup", speedup(results))
    report(results)


if __name__ == "__main__":
    main()
