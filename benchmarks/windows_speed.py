"""Benchmark: how fast the weather windows are on the shipped 22-year hindcast.

    python -m benchmarks.windows_speed [--quick] [--out-dir DIR]

The shipped A-frame study (benchmarks/results/operability_aframe: 3 controllers, 4 relative
headings) and the shipped NORA10 series (64,280 steps of 3 h): the windows and the campaign
of ten 12 h lifts of every controller at each of the 4 study headings held relative to the
waves (12 limit sources), timed together in this process after one warm-up; then the same
with the heading policy ``best``, and reading the series. Medians over the repeats. Then
``ocp windows problems/aframe_operability.yaml --study ...`` in a fresh process, with and
without its figures and report (wall time, imports included).
Writes <out-dir>/windows_speed.{md,json} (``--quick``: one repeat and one process run each;
windows_speed_quick.*).
"""
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from offshore_ocp.analysis.hindcast import read_hindcast
from offshore_ocp.analysis.window_limits import StudyTable
from offshore_ocp.analysis.windows_run import run_windows
from offshore_ocp.schema.windows import WindowsConfig

from .harness import arguments, environment, header_lines, load_average

ROOT = Path(__file__).resolve().parent.parent
STUDY = ROOT / "benchmarks" / "results" / "operability_aframe"
PROBLEM = ROOT / "problems" / "aframe_operability.yaml"
TARGET_S = 5.0          # 3 controllers x 4 headings on the 22-year series


def median_time(fn, repeats):
    fn()                                                     # warm-up: numpy's first calls
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), times


def every_heading(series, table):
    for heading in table.headings_deg:
        cfg = WindowsConfig(duration_h=12, heading="relative", heading_deg=float(heading))
        results, _ = run_windows(cfg, series, table)
        assert len(results) == len(table.controllers)


def cli_run(plots):
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [sys.executable, "-m", "offshore_ocp.cli", "windows", str(PROBLEM), "--study", str(STUDY),
               "--out", str(Path(tmp) / "w"), *([] if plots else ["--no-plot"])]
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True, cwd=ROOT)
        return time.perf_counter() - t0


def measure(repeats, processes):
    series = read_hindcast()
    table = StudyTable.from_summary(json.loads((STUDY / "operability.json").read_text()))
    sources = len(table.controllers) * len(table.headings_deg)
    grid_s, grid_all = median_time(lambda: every_heading(series, table), repeats)
    best_s, _ = median_time(lambda: run_windows(WindowsConfig(duration_h=12), series, table), repeats)
    read_s, _ = median_time(read_hindcast, repeats)
    cli = {name: statistics.median(cli_run(plots) for _ in range(processes))
           for name, plots in (("cli_no_plot_s", False), ("cli_with_figures_and_report_s", True))}
    return {"steps": int(series.hs_m.size), "controllers": list(table.controllers),
            "headings_deg": [float(h) for h in table.headings_deg], "limit_sources": sources,
            "windows_all_headings_s": grid_s, "windows_all_headings_runs_s": grid_all,
            "windows_best_heading_s": best_s, "read_hindcast_s": read_s, **cli,
            "target_s": TARGET_S, "meets_target": grid_s < TARGET_S, "repeats": repeats}


def report(r, env, total_s):
    lines = ["# Weather windows: speed on the shipped 22-year hindcast", "", *header_lines(env, total_s), "",
             f"The shipped A-frame study ({', '.join(r['controllers'])}; headings "
             f"{', '.join(f'{h:g}' for h in r['headings_deg'])} deg) on the NORA10 series ({r['steps']} steps of "
             f"3 h); T_POP 12 h, a campaign of ten. Medians of {r['repeats']} after a warm-up.", "",
             "| what | time [s] |", "| --- | ---: |",
             f"| windows + campaigns, {r['limit_sources']} sources (each controller at each heading, relative) | "
             f"{r['windows_all_headings_s']:.3f} (target < {r['target_s']:g}: "
             f"{'met' if r['meets_target'] else 'not met'}) |",
             f"| the same, heading `best` ({len(r['controllers'])} sources) | {r['windows_best_heading_s']:.3f} |",
             f"| reading the series (gzip text, checks) | {r['read_hindcast_s']:.3f} |",
             f"| `ocp windows ... --no-plot`, a fresh process | {r['cli_no_plot_s']:.2f} |",
             f"| `ocp windows ...` with windows.png, campaign.png, report.html | "
             f"{r['cli_with_figures_and_report_s']:.2f} |", ""]
    return "\n".join(lines)


def main(argv=None):
    args, command = arguments("windows_speed.py", __doc__, "one repeat, one process run each", argv)
    load0, t0 = load_average(), time.perf_counter()
    r = measure(repeats=1 if args.quick else 7, processes=1 if args.quick else 3)
    total = time.perf_counter() - t0
    env = environment(command, load0, load_average())
    out, stem = Path(args.out_dir), "windows_speed" + ("_quick" if args.quick else "")
    out.mkdir(parents=True, exist_ok=True)
    (out / f"{stem}.json").write_text(json.dumps({"environment": env, "total_s": total, **r}, indent=1) + "\n")
    (out / f"{stem}.md").write_text(report(r, env, total))
    print(report(r, env, total))


if __name__ == "__main__":
    main()
