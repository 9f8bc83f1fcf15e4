"""Benchmark: the jib crane's operability, 8 Hs x 9 Tp x 4 headings x 3 seeds with the drives
idle and the IK feedforward + PID, and the MPC on a sub-grid.

    python -m benchmarks.operability_jib_crane [table|mpc|report ...] [--out-dir DIR]

- table: problems/jib_crane_operability.yaml with the idle and PID controllers (bisect) on a
  local Dask cluster of 2 workers; its files in results/operability_jib_crane/;
- mpc: the three controllers on Tp 9 s, headings 150 and 90 deg, 3 seeds (bisect): the MPC's
  column next to the others' and its cost per case (a 120 s MPC case is two orders of
  magnitude dearer than a compiled one, so the full grid with MPC is left to a cluster).
"""
import tempfile
from pathlib import Path

from ._operability import ROOT, load_phases, phase_arguments, run_study, save_phase, study_lines, study_variant
from .harness import environment, header_lines, load_average, write_markdown

NAME = "operability_jib_crane"
PROBLEM = ROOT / "problems/jib_crane_operability.yaml"
PHASES = ("table", "mpc")


def _phase(results, phase, folder, **block):
    with tempfile.TemporaryDirectory() as tmp:
        path = study_variant(PROBLEM, Path(tmp), f"{NAME}_{phase}", **block)
        load0 = load_average()
        wall, s = run_study(path, folder, "--workers", "2", "--fresh")
    (folder / "cases.jsonl").unlink(missing_ok=True)
    return {"wall_time_s": wall, "summary": {k: v for k, v in s.items() if k != "problem"},
            "environment": environment(f"python benchmarks/{NAME}.py {phase}", load0, load_average())}


def _section(s, title):
    return [f"## {title}", ""] + study_lines(s, "###")


def report(results):
    phases = load_phases(results, NAME, PHASES)
    lines = [f"# Operability of the jib crane's load stabilisation ({PROBLEM.relative_to(ROOT)})", ""]
    if "table" in phases:
        lines += header_lines(phases["table"]["environment"], phases["table"]["wall_time_s"]) + [""]
        lines += _section(phases["table"]["summary"], "idle and PID over the whole grid")
        lines += ["![Hs-Tp maps](operability_jib_crane/operability.png)", "",
                  "![limiting Hs against heading](operability_jib_crane/polar.png)", ""]
    if "mpc" in phases:
        m = phases["mpc"]
        lines += [f"- MPC phase: load average at start {m['environment']['load_average_1_5_15_min_at_start']}, "
                  f"at end {m['environment']['load_average_1_5_15_min_at_end']}", ""]
        lines += _section(m["summary"], "idle, PID and MPC on a sub-grid")
    write_markdown(Path(results) / NAME, lines)


def main():
    args = phase_arguments(__doc__, PHASES)
    results = Path(args.out_dir)
    for phase in args.phases:
        if phase == "table":
            save_phase(results, NAME, "table", _phase(results, "table", results / NAME,
                                                      controllers=["idle", "pid"]))
        elif phase == "mpc":
            save_phase(results, NAME, "mpc", _phase(results, "mpc", results / f"{NAME}_mpc", tp_s=[9.0],
                                                    headings_deg=[150.0, 90.0]))
    report(results)


if __name__ == "__main__":
    main()
