"""Shared by the operability benchmarks: run ``ocp operability`` as a user does, time it,
and write the phases' results and the markdown that sums them up."""
import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

import yaml

from .harness import RESULTS

ROOT = Path(__file__).resolve().parent.parent


def phase_arguments(doc, phases, argv=None):
    """An operability benchmark's command line: the phases to run (all by default; "report"
    only rewrites the markdown) and ``--out-dir`` (default benchmarks/results)."""
    ap = argparse.ArgumentParser(description=doc.splitlines()[0])
    ap.add_argument("phases", nargs="*", choices=tuple(phases) + ("report",), default=list(phases))
    ap.add_argument("--out-dir", default=str(RESULTS))
    return ap.parse_args(argv)


def study_variant(problem, folder, name, **block):
    """A copy of ``problem`` with its operability block changed, written into ``folder``."""
    data = yaml.safe_load(Path(problem).read_text())
    data["operability"] = {**data["operability"], **block}
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def run_study(problem, out, *options):
    """(wall time of the whole command, operability.json) of one ``ocp operability`` run."""
    command = [sys.executable, "-m", "offshore_ocp.cli", "operability", str(problem), "--out", str(out),
               "--no-progress", *options]
    start = time.perf_counter()
    done = subprocess.run(command, capture_output=True, text=True)
    wall = time.perf_counter() - start
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(command)} failed: {done.stderr.strip()}")
    print(done.stdout, file=sys.stderr, flush=True)
    return wall, json.loads((Path(out) / "operability.json").read_text())


def save_phase(results, name, phase, data):
    path = Path(results) / f"{name}_{phase}.json"
    path.write_text(json.dumps(data, indent=2) + "\n")
    return path


def load_phases(results, name, phases):
    out = {}
    for phase in phases:
        path = Path(results) / f"{name}_{phase}.json"
        if path.exists():
            out[phase] = json.loads(path.read_text())
    return out


def limits_table(summary, controller):
    """Markdown rows: heading x Tp of the limiting Hs (">= top": every cell of the column passed)."""
    tp = summary["tp_s"]
    lines = ["| heading [deg] | " + " | ".join(f"Tp {t:g} s" for t in tp) + " | workability |",
             "|---|" + "---|" * (len(tp) + 1)]
    for h, row in summary["limiting_hs_m"][controller].items():
        top = max(summary["hs_m"])
        cells = ["< " + f"{summary['hs_m'][0]:g}" if v is None else (f">= {v:g}" if v == top else f"{v:g}")
                 for v in row.values()]
        lines.append(f"| {h} | " + " | ".join(cells) + f" | {summary['workability_pct'][controller][h]:.1f} % |")
    lines.append("| best heading | " + " | " * (len(tp) - 1) +
                 f" | {summary['workability_pct'][controller]['best_heading']:.1f} % |")
    return lines


def study_lines(s, level="##"):
    """Markdown of one study: its grid, criteria, cases and per-case times, then per
    controller the limiting-Hs table (headings at ``level``)."""
    lines = [f"{len(s['hs_m'])} Hs x {len(s['tp_s'])} Tp x {len(s['headings_deg'])} headings x {len(s['seeds'])} "
             f"seeds x {', '.join(s['controllers'])}; {s['duration_s']:g} s per realisation; search {s['search']}; "
             "criteria " + ", ".join(f"{k} {v}" for k, v in s["criteria"].items()) + ".", "",
             f"Cases run: {s['cases_total']} of the full grid's {s['cases_of_the_full_grid']} "
             f"({s['cases_failed']} failed to run) in {s['wall_time_s']:.0f} s on {s['executor']}; median wall "
             "time per case: " + ", ".join(f"{c} {v:.2f} s" for c, v in s["per_case_wall_time_s"].items()) + ".",
             ""]
    for c in s["controllers"]:
        lines += [f"{level} {c}: limiting Hs [m] and workability (scatter: {Path(s['scatter']['source']).name})",
                  ""] + limits_table(s, c) + [""]
    return lines
