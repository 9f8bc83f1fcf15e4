"""The harness every benchmark uses: its command line, what machine and code it ran on, runs
in a fresh interpreter, medians, and the Markdown file it writes.

Each benchmark is a module of this package, run from the repository root as
``python -m benchmarks.NAME [--quick] [--out-dir DIR] ...``.
"""
import argparse
import json
import os
import platform
import shlex
import statistics
import subprocess
import sys
import tempfile
from datetime import datetime, timezone
from pathlib import Path

import casadi
import numpy as np
import scipy

import offshore_ocp

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "benchmarks" / "results"
#: the 1-min load average below which a run on the 2-core machine counts as quiet (the
#: benchmark's own process makes about 1)
QUIET_LOAD = 1.3


class FreshRunError(RuntimeError):
    """A run in a fresh interpreter failed: the message is its last line of output."""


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
    module = Path(script).stem
    return args, " ".join(["python", "-m", f"benchmarks.{module}", *map(shlex.quote, used)])


def fresh_run(module, args, env=None, timeout=None, result_option=None):
    """``python -m benchmarks.<module> args`` in a fresh interpreter, from the repository root
    (each run pays its own imports and builds, nothing is warm from the last): (its figures,
    everything it printed). The figures are the JSON its stdout's last line holds, or, with
    ``result_option`` (for runs whose solvers print from C as well), the JSON it writes to the
    file named after that option. ``env`` is added to this process's environment.
    FreshRunError if it fails or gives no figures; subprocess.TimeoutExpired after ``timeout``
    seconds."""
    argv = [sys.executable, "-m", f"benchmarks.{module}", *map(str, args)]
    with tempfile.TemporaryDirectory() as tmp:
        result = Path(tmp) / "result.json"
        if result_option is not None:
            argv += [result_option, str(result)]
        proc = subprocess.run(argv, capture_output=True, text=True, cwd=ROOT, timeout=timeout,
                              env=None if env is None else {**os.environ, **env})
        printed = proc.stdout + proc.stderr
        text = result.read_text() if result.exists() else ""
    lines = proc.stdout.strip().splitlines()
    if proc.returncode != 0 or not (text if result_option else lines):
        last = (proc.stderr.strip() or proc.stdout.strip() or "no output").splitlines()[-1]
        raise FreshRunError(f"exit {proc.returncode}: {last}")
    try:
        return json.loads(text if result_option else lines[-1]), printed
    except ValueError:
        raise FreshRunError(f"no figures in its output: {(text or lines[-1])[:200]}") from None


def median(values):
    """The median of the values that are not None; None if there are none."""
    kept = [v for v in values if v is not None]
    return statistics.median(kept) if kept else None


def write_markdown(out, lines):
    """``out`` with the suffix .md: the lines, one per line; says so on stderr."""
    path = Path(out).with_suffix(".md")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n")
    print(f"wrote {path}", file=sys.stderr)
    return path


def git_commit():
    """(the repository's commit, whether the work tree has uncommitted changes); (None, None)
    outside a git checkout."""
    try:
        commit = subprocess.run(["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True, text=True,
                                check=True).stdout.strip()
        dirty = bool(subprocess.run(["git", "status", "--porcelain"], cwd=ROOT, capture_output=True, text=True,
                                    check=True).stdout.strip())
    except (OSError, subprocess.CalledProcessError):
        return None, None
    return commit, dirty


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
        **dict(zip(("git_commit", "git_dirty"), git_commit())),
    }


def header_lines(env, total_s):
    """The provenance lines every results file starts with (markdown list items)."""
    la0, la1 = env["load_average_1_5_15_min_at_start"], env["load_average_1_5_15_min_at_end"]
    busy = max((la0 or [0])[:1] + (la1 or [0])[:1]) > QUIET_LOAD
    return [
        f"- date (UTC): {env['date_utc']}",
        f"- machine: {env['platform']}, {env['cpu']}, {env['cpu_count']} CPUs",
        f"- versions: offshore_ocp {env['offshore_ocp']}, casadi {env['casadi']}, numpy {env['numpy']}, "
        f"scipy {env['scipy']}, Python {env['python']}",
        f"- command: `{env['command']}` (run from the repository root)",
        *([f"- git commit: {env['git_commit']}" + (" (with uncommitted changes)" if env.get("git_dirty") else "")]
          if env.get("git_commit") else []),
        f"- total runtime: {total_s:.1f} s",
        f"- load average (1, 5, 15 min) at start {la0}, at end {la1}"
        + (" -- the machine was busy: timings are inflated" if busy else ""),
    ]
