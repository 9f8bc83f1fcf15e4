"""What machine a benchmark ran on, and its command line: shared by the benchmark scripts."""
import argparse
import os
import platform
import shlex
import sys
from datetime import datetime, timezone
from pathlib import Path

import casadi
import numpy as np
import scipy

import offshore_ocp

RESULTS = Path(__file__).resolve().parent / "results"


def arguments(script, doc, quick_help, argv=None, extra=None):
    """Parse a benchmark's ``--quick`` and ``--out-dir`` (default benchmarks/results), and
    the options ``extra(parser)`` adds; returns (args, the command line as run, quoted,
    for the results' provenance)."""
    ap = argparse.ArgumentParser(description=doc.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help=quick_help)
    ap.add_argument("--out-dir", default=str(RESULTS))
    if extra is not None:
        extra(ap)
    args = ap.parse_args(argv)
    used = sys.argv[1:] if argv is None else list(argv)
    return args, " ".join(["python", f"benchmarks/{script}", *map(shlex.quote, used)])


def cpu_name():
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.lower().startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def load_average():
    try:
        return [round(v, 2) for v in os.getloadavg()]
    except (OSError, AttributeError):
        return None


def environment(command, load_start, load_end):
    """Date, machine, versions, command and the load average around the run."""
    return {
        "load_average_1_5_15_min_at_start": load_start, "load_average_1_5_15_min_at_end": load_end,
        "date_utc": datetime.now(timezone.utc).isoformat(timespec="seconds"),
        "platform": platform.platform(), "machine": platform.machine(), "cpu": cpu_name(),
        "cpu_count": os.cpu_count(), "python": platform.python_version(),
        "offshore_ocp": offshore_ocp.__version__, "casadi": casadi.__version__,
        "numpy": np.__version__, "scipy": scipy.__version__, "command": command,
    }


def header_lines(env, total_s):
    """The provenance lines every results file starts with (markdown list items)."""
    la0, la1 = env["load_average_1_5_15_min_at_start"], env["load_average_1_5_15_min_at_end"]
    busy = max((la0 or [0])[:1] + (la1 or [0])[:1]) > 0.5
    return [
        f"- date (UTC): {env['date_utc']}",
        f"- machine: {env['platform']}, {env['cpu']}, {env['cpu_count']} CPUs",
        f"- versions: offshore_ocp {env['offshore_ocp']}, casadi {env['casadi']}, numpy {env['numpy']}, "
        f"scipy {env['scipy']}, Python {env['python']}",
        f"- command: `{env['command']}` (run from the repository root)",
        f"- total runtime: {total_s:.1f} s",
        f"- load average (1, 5, 15 min) at start {la0}, at end {la1}"
        + (" -- the machine was busy: timings are inflated" if busy else ""),
    ]
