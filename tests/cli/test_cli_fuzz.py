"""Generated hostile command lines and input files for every verb, beyond the problem
file's schema (``tests/core/test_schema_fuzz.py``): ``ocp operability``'s options, folders
and named files, ``ocp vessel``'s RAO files and sea options, ``ocp codegen``'s options,
``ocp windows``' options, hindcasts and study folders, ``ocp export-fmu``'s options, problem
files and compilers, and the options, folders and files of ``validate``, ``solve``, ``verify``
(``--from``), ``simulate`` (``--compiled``) and ``sweep``.

Each verb's generator varies one option or file at a time from a good command (every value
of every dimension), then draws combinations from ``random.Random(SEED)``. Each case runs
``ocp`` in this process, in a folder of its own, and ends in one of two ways:

- refused: exit 2, one line on stderr (``error: ...``) naming one of the option, file or key
  that was changed, no traceback, and the folder as it was (nothing created, changed or
  removed);
- accepted: exit 0, or the command reached the verb's expensive work (the Dask cluster or
  the study, the C code, the compiler, windows on a long hindcast, the solver, the closed
  loop, the full model, the sweep), which is stopped here to keep the suite fast; with
  nothing created before it, but for codegen and export-fmu, whose work is the writing
  (export-fmu writes its FMUs with an empty library where the C compiler's would be, but
  for a compiler of the case's own, which runs).

Anything else ends badly: another exit code, more lines, a traceback or internal error, an
exception out of ``main``, a changed folder, or a case past ``CASE_SECONDS``. The counts per
verb are printed; none may end badly.
"""
import dataclasses
import gzip
import hashlib
import json
import os
import random
import re
import signal
import time
from collections import Counter
from pathlib import Path

import pytest
import yaml
from conftest import ROOT, problem_data

SEED = 20261225
COMBINATIONS = {"operability": 40, "vessel": 30, "codegen": 12, "windows": 30, "export-fmu": 20}
CASE_SECONDS = 30
#: the verbs that create nothing before their work starts (codegen's work is the writing)
UNTOUCHED_UNTIL_WORK = ("operability", "windows", "solve", "verify", "simulate", "sweep")
LONGEST_SERIES = 1000       # ocp windows runs on a series this long; a longer one stops as reached
STUDY = ROOT / "benchmarks" / "results" / "operability_aframe"
CORES = os.cpu_count() or 1
BLOCK = {"hs_m": [0.5, 1.0], "tp_s": [7.0], "headings_deg": [180.0], "seeds": [1], "duration_s": 60.0,
         "controllers": ["idle"], "criteria": {"load_heave_std_m": {"max": 0.05}}}


class Reached(BaseException):
    """The verb got to its expensive work: every check passed."""


class TimedOut(BaseException):
    pass


@dataclasses.dataclass
class Case:
    verb: str
    label: str
    build: object           # folder -> argv (writes the case's files into the folder)
    names: tuple            # the refusal names one of these (an option, a file, a key)
    env: object = None      # folder -> {variable: value} set while the case runs, or None


# ----------------------------------------------------------------------------- files


def _dump(path, data):
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def _sparse(path, size=2**30):
    with open(path, "wb") as f:
        f.truncate(size)
    return path


def _fifo(path):
    os.mkfifo(path)
    return path


# the hostile forms of a file the command names: name -> writer(path) (None: leave it missing)
HOSTILE_FILES = {
    "missing": None,
    "folder": lambda p: p.mkdir(),
    "fifo": _fifo,
    "empty": lambda p: p.write_bytes(b""),
    "binary": lambda p: p.write_bytes(bytes(range(256)) * 8),
    "latin-1": lambda p: p.write_bytes("hs_m,tp_s\n1,caf\xe9\n".encode("latin-1")),
    "utf-16": lambda p: p.write_text("hs_m,tp_s\n1,2\n", encoding="utf-16"),
    "nul": lambda p: p.write_bytes(b"hs_m,tp_s\n1,\x002\n"),
    "sparse 1 GiB": _sparse,
    "dangling link": lambda p: p.symlink_to(p.parent / "nowhere"),
    "one long line": lambda p: p.write_bytes(b"9" * 300_000),
}
DEVICE_FILES = ("/dev/zero", "/dev/null")


def hostile_file(kind, path):
    if kind in DEVICE_FILES:
        return Path(kind)
    writer = HOSTILE_FILES[kind]
    if writer is not None:
        writer(path)
    return path


def _problem(folder, kind, data, name="p.yaml"):
    """The problem file: ``data`` as YAML, or a hostile form of it."""
    path = folder / name
    if kind == "good":
        return _dump(path, data)
    if kind == "bel":
        text = yaml.safe_dump(data, sort_keys=False).replace("name: ", "name: bell\x07", 1)
        path.write_text(text)
        return path
    if kind == "set tag":
        text = yaml.safe_dump(data, sort_keys=False)
        path.write_text(text + "extra_vector: !!set {1: null, 2: null}\n")
        return path
    if kind == "anchor bomb":
        lines = ["a0: &a0 [x, x, x, x, x, x, x, x, x, x]"]
        lines += [f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 10) + "]" for i in range(1, 9)]
        path.write_text("\n".join(lines) + "\n")
        return path
    return hostile_file(kind, path)


PROBLEM_KINDS = ("good", "bel", "set tag", "anchor bomb", *HOSTILE_FILES, *DEVICE_FILES)


def _out(folder, kind, problem=None):
    """An --out value of the kind, made ready in ``folder``."""
    if kind == "new":
        return folder / "out"
    if kind == "nested new":
        return folder / "a" / "b" / "out"
    if kind == "empty folder":
        (folder / "out").mkdir()
        return folder / "out"
    if kind == "a file":
        (folder / "out").write_text("the user's notes\n")
        return folder / "out"
    if kind == "under a file":
        (folder / "notes").write_text("the user's notes\n")
        return folder / "notes" / "out"
    if kind == "foreign files":
        (folder / "out").mkdir()
        (folder / "out" / "thesis.tex").write_text("\\chapter{}\n")
        return folder / "out"
    if kind == "binary store":
        (folder / "out").mkdir()
        (folder / "out" / "cases.jsonl").write_bytes(b"\x00\xff\xfe" * 40)
        return folder / "out"
    if kind == "text store":
        (folder / "out").mkdir()
        (folder / "out" / "cases.jsonl").write_text("time,value\n1,2\n")
        return folder / "out"
    if kind == "fifo store":
        (folder / "out").mkdir()
        os.mkfifo(folder / "out" / "cases.jsonl")
        return folder / "out"
    if kind == "dangling link":
        (folder / "out").symlink_to(folder / "nowhere")
        return folder / "out"
    if kind == "the problem file":
        return problem
    if kind == "name too long":
        return folder / ("o" * 300)
    return Path(kind)                       # an absolute path given as is


OUT_KINDS = ("new", "nested new", "empty folder", "a file", "under a file", "foreign files", "dangling link",
             "the problem file", "name too long", "/proc/ocp_fuzz", "/sys/ocp_fuzz", "/dev/null", "/proc")
STORE_KINDS = ("binary store", "text store", "fifo store")


# ----------------------------------------------------------------------------- ocp operability


WORKERS = ("-1", "0", "1", "2", str(4 * CORES), str(4 * CORES + 1), "1000", "1e20", str(10**20), "abc", "",
           "1.5", "0x10", " 3", "+2", "-0", "\u0663", "1_0", "9" * 400, "nan")
SCHEDULERS = ("", " ", "\t", "tcp://", "x" * 5000, "tls://127.0.0.1:1", "tcp://127.0.0.1:1", "inproc://x",
              "tcp://[::1", "\u00e9://h")
SCATTER = ("missing", "folder", "fifo", "empty", "binary", "latin-1", "sparse 1 GiB", "one long line",
           "/etc/passwd", "the problem file", "/dev/zero", "no rows", "negative probability", "nan row")
FLAGS = ("--dashboard", "--fresh", "--no-plot", "--no-progress")


def _scatter(folder, kind, problem_name):
    path = folder / "scatter.csv"
    if kind == "the problem file":
        return problem_name
    if kind == "/etc/passwd":
        return "/etc/passwd"
    if kind == "no rows":
        path.write_text("hs_m,tp_s,probability\n")
    elif kind == "negative probability":
        path.write_text("hs_m,tp_s,probability\n1.0,8.0,-0.5\n2.0,9.0,1.5\n")
    elif kind == "nan row":
        path.write_text("hs_m,tp_s,probability\nnan,8.0,0.5\n2.0,9.0,0.5\n")
    else:
        return str(hostile_file(kind, path))
    return "scatter.csv"


def operability_case(choice):
    """choice: {dimension: value}; the rest as the good command."""
    def build(folder):
        data = problem_data("aframe_mpc.yaml", operability=dict(BLOCK))
        if "scatter" in choice:
            data["operability"]["scatter"] = {"file": _scatter(folder, choice["scatter"], "p.yaml")}
        problem = _problem(folder, choice.get("problem", "good"), data)
        out = _out(folder, choice.get("out", "new"), problem)
        argv = ["operability", problem, "--out", out]
        if "workers" in choice:
            argv += ["--workers", choice["workers"]]
        if "scheduler" in choice:
            argv += ["--scheduler", choice["scheduler"]]
        return argv + list(choice.get("flags", ()))
    names = {"workers": ("--workers",), "scheduler": ("--scheduler",), "out": ("--out", "cases.jsonl"),
             "flags": ("--dashboard", "--workers"), "scatter": ("operability.scatter.file",),
             "problem": ("p.yaml", *DEVICE_FILES)}
    label = ", ".join(f"{k} {v!r}"[:80] for k, v in choice.items()) or "good"
    return Case("operability", label, build, tuple(n for k in choice for n in names[k]))


def operability_cases(rng):
    one_at_a_time = ([{"workers": w} for w in WORKERS] + [{"scheduler": s} for s in SCHEDULERS]
                     + [{"out": o} for o in OUT_KINDS + STORE_KINDS]
                     + [{"out": o, "flags": ("--fresh",)} for o in STORE_KINDS]
                     + [{"flags": (f,)} for f in FLAGS] + [{"scatter": s} for s in SCATTER]
                     + [{"problem": p} for p in PROBLEM_KINDS] + [{}])
    draws = []
    for _ in range(COMBINATIONS["operability"]):
        choice = {}
        for dim, values in (("workers", WORKERS), ("scheduler", SCHEDULERS), ("out", OUT_KINDS + STORE_KINDS),
                            ("scatter", SCATTER), ("problem", PROBLEM_KINDS)):
            if rng.random() < 0.35:
                choice[dim] = rng.choice(values)
        if rng.random() < 0.5:
            choice["flags"] = tuple(rng.sample(FLAGS, rng.randint(1, len(FLAGS))))
        draws.append(choice)
    return [operability_case(c) for c in one_at_a_time + draws]


# ----------------------------------------------------------------------------- ocp vessel


SEA_VALUES = ("nan", "inf", "-inf", "-1", "0", "1e300", "1e-300", "abc", "", "1e400", "0x1p3", "2", "9", "180",
              "-180", "720")
RAO_KINDS = ("shipped", "wamit", "wamit short", "wamit 1e300", "wamit cut", "wamit nan", "wamit one period",
             "wamit text", "csv header only", "csv nan", "csv columns", "csv negative", "csv repeated",
             "csv one heading", *HOSTILE_FILES, "/dev/zero")


def _rao_file(folder, kind):
    """The RAO file of the kind, as the name the problem gives (None: the shipped table)."""
    from test_hostile_vessel import short_table

    from offshore_ocp.motion.rao import load_rao
    from offshore_ocp.motion.rao_wamit import write_wamit
    if kind == "shipped":
        return None
    if kind.startswith("wamit"):
        path = folder / "rao.4"
        if kind == "wamit short":
            short_table(path, 7.5)
            return "rao.4"
        write_wamit(load_rao(), path, ulen=1.0)
        lines = path.read_text().splitlines()
        fields = lines[8].split()
        if kind == "wamit 1e300":
            fields[3] = fields[5] = "1e300"
        elif kind == "wamit nan":
            fields[3] = "nan"
        elif kind == "wamit text":
            fields[3] = "heave"
        lines[8] = " ".join(fields)
        if kind == "wamit cut":
            lines = lines[:8] + [lines[8][:12]]
        elif kind == "wamit one period":
            first = lines[0].split()[0]
            lines = [line for line in lines if line.split()[0] == first]
        path.write_text("\n".join(lines) + "\n")
        return "rao.4"
    if kind.startswith("csv"):
        path = folder / "rao.csv"
        header = "heading_deg,omega_rad_s,dof,amplitude,phase_rad"
        rows = [f"{h},{w},{d},0.5,0.1" for h in (0, 180) for w in (0.2, 0.5, 1.0, 2.0) for d in range(1, 7)]
        if kind == "csv header only":
            rows = []
        elif kind == "csv nan":
            rows[3] = rows[3].replace("0.5,", "nan,", 1)
        elif kind == "csv columns":
            header = "a,b,c"
        elif kind == "csv negative":
            rows[5] = rows[5].replace(",0.5,", ",-0.5,", 1)
        elif kind == "csv repeated":
            rows.append(rows[0])
        elif kind == "csv one heading":
            rows = [r for r in rows if r.startswith("0,")]
        path.write_text("\n".join([header, *rows]) + "\n")
        return "rao.csv"
    return str(hostile_file(kind, folder / "rao.4"))


def vessel_case(choice):
    def build(folder):
        data = problem_data("aframe_mpc.yaml")
        rao = _rao_file(folder, choice.get("rao", "shipped"))
        if rao is not None:
            data["vessel"]["sea_state"]["rao_file"] = rao
        problem = _problem(folder, choice.get("problem", "good"), data)
        argv = ["vessel", problem, "--out", _out(folder, choice.get("out", "new"), problem), "--no-plot"]
        for option in ("--hs", "--tp", "--heading-deg"):
            if option in choice:
                argv += [option, choice[option]]
        return argv
    names = {"--hs": ("--hs",), "--tp": ("--tp",), "--heading-deg": ("--heading-deg",),
             "rao": ("rao_file", "rao.4", "rao.csv", "/dev/zero"), "out": ("--out",),
             "problem": ("p.yaml", *DEVICE_FILES)}
    label = ", ".join(f"{k} {v!r}"[:80] for k, v in choice.items()) or "good"
    return Case("vessel", label, build, tuple(n for k in choice for n in names[k]))


def vessel_cases(rng):
    one = [{"--hs": v, "--tp": "9"} for v in SEA_VALUES] + [{"--hs": "2", "--tp": v} for v in SEA_VALUES]
    one += [{"--hs": "2", "--tp": "9", "--heading-deg": v} for v in SEA_VALUES]
    one += [{"--hs": "2"}, {"--tp": "9"}, {"--heading-deg": "90"}, {}]
    one += [{"rao": r, "--hs": "2", "--tp": "9"} for r in RAO_KINDS] + [{"rao": r} for r in RAO_KINDS[:8]]
    one += [{"out": o} for o in OUT_KINDS] + [{"problem": p} for p in PROBLEM_KINDS]
    draws = []
    for _ in range(COMBINATIONS["vessel"]):
        choice = {}
        for option in ("--hs", "--tp", "--heading-deg"):
            if rng.random() < 0.5:
                choice[option] = rng.choice(SEA_VALUES)
        for dim, values in (("rao", RAO_KINDS), ("out", OUT_KINDS)):
            if rng.random() < 0.4:
                choice[dim] = rng.choice(values)
        draws.append(choice)
    return [vessel_case(c) for c in one + draws]


# ----------------------------------------------------------------------------- ocp codegen


QP_SOLVERS = ("hpipm", "qrqp", "osqp", "nonsense", "", "HPIPM")
CODEGEN_FILES = ("aframe_mpc.yaml", "jib_crane_mpc.yaml", "reel_lay.yaml", "aframe_heave.yaml")


def codegen_case(choice):
    def build(folder):
        problem = _problem(folder, choice.get("problem", "good"), problem_data(choice.get("file", "aframe_mpc.yaml")))
        argv = ["codegen", problem]
        if choice.get("out") != "left out":
            argv += ["--out", _out(folder, choice.get("out", "new"), problem)]
        if "qp" in choice:
            argv += ["--qp-solver", choice["qp"]]
        return argv + (["--build"] if choice.get("build") else [])
    names = {"out": ("--out",), "qp": ("--qp-solver", "qp_solver"), "build": ("--build",),
             "file": ("device", "codegen", "closed_loop"), "problem": ("p.yaml", *DEVICE_FILES)}
    label = ", ".join(f"{k} {v!r}"[:80] for k, v in choice.items()) or "good"
    return Case("codegen", label, build, tuple(n for k in choice for n in names[k]))


def codegen_cases(rng):
    one = ([{"out": o} for o in OUT_KINDS + ("left out",)] + [{"qp": q} for q in QP_SOLVERS]
           + [{"build": True}] + [{"file": f} for f in CODEGEN_FILES] + [{"problem": p} for p in PROBLEM_KINDS])
    draws = [{"out": rng.choice(OUT_KINDS), "qp": rng.choice(QP_SOLVERS), "file": rng.choice(CODEGEN_FILES),
              "build": rng.random() < 0.5} for _ in range(COMBINATIONS["codegen"])]
    return [codegen_case(c) for c in one + draws]


# ----------------------------------------------------------------------------- ocp windows


HINDCASTS = ("shipped", "csv", "csv header only", "csv one row", "csv nan", "csv unsorted", "csv hs 100",
             "csv no tp", "gzip garbage", "gzip cut", *HOSTILE_FILES, "/dev/zero")
STUDIES = ("shipped", "missing", "empty folder", "a file", "garbage json", "binary json", "fifo json",
           "json list", "json of another problem", "provenance a list", "deep json")


def _hindcast(folder, kind):
    if kind == "shipped":
        return None
    path = folder / "series.csv"
    times = [f"2001-01-{d:02d}T{h:02d}" for d in range(1, 11) for h in range(0, 24, 3)]
    rows = [f"{t},{1.0 + (i % 7) * 0.4:.2f},8" for i, t in enumerate(times)]
    header = "time,hs_m,tp_s"
    if kind == "csv header only":
        rows = []
    elif kind == "csv one row":
        rows = rows[:1]
    elif kind == "csv nan":
        rows[4] = rows[4].replace(",8", ",nan")
    elif kind == "csv unsorted":
        rows[3], rows[6] = rows[6], rows[3]
    elif kind == "csv hs 100":
        rows[2] = rows[2].split(",")[0] + ",100,8"
    elif kind == "csv no tp":
        header, rows = "time,hs_m", [r.rsplit(",", 1)[0] for r in rows]
    elif kind.startswith("gzip"):
        blob = gzip.compress(("\n".join([header, *rows]) + "\n").encode())
        path.write_bytes(b"\x1f\x8b\x08\x00garbage" if kind == "gzip garbage" else blob[:-10])
        return "series.csv"
    elif kind != "csv":
        return str(hostile_file(kind, path))
    path.write_text("\n".join([header, *rows]) + "\n")
    return "series.csv"


def _study_folder(folder, kind):
    if kind == "shipped":
        return STUDY
    path = folder / "study"
    if kind == "missing":
        return path
    if kind == "a file":
        path.write_text("notes\n")
        return path
    path.mkdir()
    target = path / "operability.json"
    if kind == "garbage json":
        target.write_text("{not json")
    elif kind == "binary json":
        target.write_bytes(b"\xff\xfe\x00" * 30)
    elif kind == "fifo json":
        os.mkfifo(target)
    elif kind == "json list":
        target.write_text("[1, 2, 3]\n")
    elif kind == "provenance a list":
        summary = json.loads((STUDY / "operability.json").read_text())
        target.write_text(json.dumps({**summary, "provenance": [1, 2]}))
    elif kind == "deep json":
        target.write_text("[" * 100_000 + "]" * 100_000)
    elif kind == "json of another problem":
        target.write_text((STUDY / "operability.json").read_text().replace('"hs_m"', '"hs_x"', 1))
    return path


def windows_case(choice):
    def build(folder):
        if choice.get("source", "fixed") == "fixed":
            data = {"name": "fixed limit", "windows": {"duration_h": 12, "limit": {"hs_m": 2.0}}}
            block = data["windows"]
        else:
            data = problem_data("aframe_operability.yaml")
            block = data["windows"]
        series = _hindcast(folder, choice.get("hindcast", "shipped"))
        if series is not None:
            block["hindcast"] = {"file": series}
        problem = _problem(folder, choice.get("problem", "good"), data)
        argv = ["windows", problem, "--out", _out(folder, choice.get("out", "new"), problem), "--no-plot",
                "--no-progress"]
        if choice.get("source") == "study":
            argv += ["--study", _study_folder(folder, choice.get("study", "shipped"))]
        if "run" in choice:
            argv += ["--run-study", "--workers", choice["run"]]
        return argv
    names = {"hindcast": ("windows.hindcast.file", "series.csv", "/dev/zero"), "out": ("--out",),
             "study": ("study", "operability.json"), "run": ("--workers", "--run-study"),
             "problem": ("p.yaml", *DEVICE_FILES),
             "source": ()}
    label = ", ".join(f"{k} {v!r}"[:80] for k, v in choice.items()) or "good"
    return Case("windows", label, build, tuple(n for k in choice for n in names[k]))


def windows_cases(rng):
    one = ([{"hindcast": h} for h in HINDCASTS] + [{"out": o} for o in OUT_KINDS]
           + [{"source": "study", "study": s} for s in STUDIES]
           + [{"source": "study", "study": "missing", "run": w} for w in WORKERS[:12]]
           + [{"problem": p} for p in PROBLEM_KINDS] + [{}])
    draws = []
    for _ in range(COMBINATIONS["windows"]):
        choice = {"source": rng.choice(("fixed", "study"))}
        if rng.random() < 0.6:
            choice["hindcast"] = rng.choice(HINDCASTS)
        if rng.random() < 0.3:
            choice["out"] = rng.choice(OUT_KINDS)
        if choice["source"] == "study":
            choice["study"] = rng.choice(STUDIES)
            if rng.random() < 0.3:
                choice["run"] = rng.choice(WORKERS)
        draws.append(choice)
    return [windows_case(c) for c in one + draws]


# ----------------------------------------------------------------------------- ocp export-fmu


FMU_FILES = ("aframe_mpc.yaml", "jib_crane_mpc.yaml", "aframe_heave.yaml", "jib_crane_aux.yaml", "reel_lay.yaml")
FMU_CONTROLLERS = ("pid", "mpc", "", "PID", "lqr", "mpc ")
# the problem file's name: the FMUs' C identifiers are made from its stem
FMU_STEMS = ("p.yaml", "caf\u00e9.yaml", "1st run.yaml", "-x.yaml", ".yaml", "a.b.yaml", "\u0663.yaml",
             "o" * 250 + ".yaml")
# closed-loop blocks the schema takes: the FMU's table holds one column per period
FMU_LOOPS = ({"closed_loop.delay_s": 0.0}, {"closed_loop.duration_s": 0.1, "closed_loop.settle_s": 0.0},
             {"closed_loop.duration_s": 36000.0}, {"closed_loop.period_s": 0.001, "closed_loop.substeps": 1},
             {"closed_loop.duration_s": 30.0, "closed_loop.period_s": 1.0, "closed_loop.delay_s": 10.0})
COMPILERS = ("none", "failing")
FAKE_CC = "fuzz_cc"                # the folder of a compiler that fails; the build stub runs it
SHORT_LOOP = {"closed_loop.duration_s": 30.0, "closed_loop.history_s": 30.0}
C_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def _compiler_env(folder, kind):
    """PATH with no cc on it, or with one that fails as a compiler does."""
    bin_dir = folder / FAKE_CC
    bin_dir.mkdir()
    if kind == "failing":
        cc = bin_dir / "cc"
        cc.write_text("#!/bin/sh\necho 'fmu.c:1:1: error: out of fuzz' >&2\nexit 1\n")
        cc.chmod(0o755)
    return {"PATH": str(bin_dir)}


def fmu_case(choice):
    stem = choice.get("stem", "p.yaml")

    def build(folder):
        name = choice.get("file", "aframe_mpc.yaml")
        changes = {} if name == "reel_lay.yaml" else {**SHORT_LOOP, **choice.get("loop", {})}
        problem = _problem(folder, choice.get("problem", "good"), problem_data(name, **changes), name=stem)
        argv = ["export-fmu", problem]
        if choice.get("out") != "left out":
            argv += ["--out", _out(folder, choice.get("out", "new"), problem)]
        if "controller" in choice:
            argv += ["--controller", choice["controller"]]
        return argv

    def env(folder):
        return _compiler_env(folder, choice["compiler"]) if "compiler" in choice else None
    names = {"out": ("--out",), "controller": ("--controller",), "file": ("has no FMU export",),
             "loop": ("closed_loop",), "compiler": ("cc",), "stem": (stem,), "problem": (stem, *DEVICE_FILES)}
    label = ", ".join(f"{k} {v!r}"[:80] for k, v in choice.items()) or "good"
    return Case("export-fmu", label, build, tuple(n for k in choice for n in names[k]), env)


def fmu_cases(rng):
    one = ([{"out": o} for o in OUT_KINDS + ("left out",)] + [{"controller": c} for c in FMU_CONTROLLERS]
           + [{"file": f} for f in FMU_FILES] + [{"file": f, "controller": "mpc"} for f in FMU_FILES]
           + [{"stem": s} for s in FMU_STEMS] + [{"loop": x} for x in FMU_LOOPS]
           + [{"compiler": c, "out": o} for c in COMPILERS for o in ("new", "nested new")]
           + [{"problem": p} for p in PROBLEM_KINDS] + [{}])
    draws = []
    for _ in range(COMBINATIONS["export-fmu"]):
        choice = {}
        for dim, values in (("out", OUT_KINDS), ("controller", FMU_CONTROLLERS), ("file", FMU_FILES),
                            ("stem", FMU_STEMS), ("loop", FMU_LOOPS), ("compiler", COMPILERS)):
            if rng.random() < 0.3:
                choice[dim] = rng.choice(values)
        draws.append(choice)
    return [fmu_case(c) for c in one + draws]


# ----------------------------------------------------------------------------- the older verbs


COMPILED = ("missing", "empty folder", "a file", "manifest a list", "manifest garbage", "manifest fifo",
            "manifest of another", "no library", "a list and a library")
FROM = ("missing", "empty folder", "a file", "good", "angle 1e300", "speed 1e300", "binary", "fifo", "header only",
        "other columns", "cut off")


def _compiled(folder, kind):
    path = folder / "compiled"
    if kind == "missing":
        return path
    if kind == "a file":
        path.write_text("x\n")
        return path
    path.mkdir()
    manifest = path / "manifest.json"
    if kind in ("manifest a list", "a list and a library"):
        manifest.write_text("[1, 2]\n")
        if kind == "a list and a library":
            (path / "libmpc_step.so").write_bytes(b"\x7fELF garbage")
    elif kind == "manifest garbage":
        manifest.write_bytes(b"\xff\x00{")
    elif kind == "manifest fifo":
        os.mkfifo(manifest)
    elif kind in ("manifest of another", "no library"):
        manifest.write_text(json.dumps({"format": "offshore_ocp mpc step", "source_sha256": "0" * 64}))
        if kind == "manifest of another":
            (path / "libmpc_step.so").write_bytes(b"\x7fELF garbage")
    return path


def _from(folder, kind):
    from test_hostile_full_models import _drive_table
    path = folder / "from"
    if kind == "missing":
        return path
    if kind == "a file":
        path.write_text("x\n")
        return path
    if kind in ("good", "angle 1e300", "speed 1e300"):
        return _drive_table(path, horizon_s=6.0, angle=1e300 if kind == "angle 1e300" else 0.0,
                            speed=1e300 if kind == "speed 1e300" else 0.0)
    path.mkdir()
    table = path / "trajectories.csv"
    if kind == "binary":
        table.write_bytes(bytes(range(256)))
    elif kind == "fifo":
        os.mkfifo(table)
    elif kind == "header only":
        table.write_text("t_s,drum_angle_rad,drum_speed_rad_s,load_z_m,rope_tension_N,idle_load_z_m\n")
    elif kind == "other columns":
        table.write_text("a,b\n0,1\n6,2\n")
    elif kind == "cut off":
        table.write_text("t_s,drum_angle_rad,drum_speed_rad_s,load_z_m,rope_tension_N,idle_load_z_m\n0,0,0,-3")
    return path


# each verb: (the shipped file and its changes, {dimension: values}, how a value becomes argv, names)
SHORT_AFRAME = ("aframe_heave.yaml", {"horizon_s": 6.0})
OLDER = {
    "validate": (SHORT_AFRAME, {"problem": PROBLEM_KINDS}),
    "solve": (SHORT_AFRAME, {"--method": ("ipopt", "sqp", "nelder-mead", "ik", "pid", "newton", ""),
                             "out": OUT_KINDS, "problem": PROBLEM_KINDS,
                             "file": ("reel_lay.yaml", "jib_crane_aux.yaml", "aframe_mpc.yaml")}),
    "verify": (SHORT_AFRAME, {"--from": FROM, "--method": ("ipopt", "sqp", "pid", ""), "out": OUT_KINDS,
                              "file": ("reel_lay.yaml", "aframe_mpc.yaml"), "problem": PROBLEM_KINDS}),
    "simulate": (("aframe_mpc.yaml", {}), {"--controller": ("mpc", "pid", "open-loop", "idle", "lqr", ""),
                                           "--solver": ("sqp", "sqp-rti", "fatrop", "ipopt", "newton"),
                                           "--qp-solver": ("hpipm", "qrqp", "osqp", "nonsense"),
                                           "--predictor": ("exact", "nonsense", ""), "--compiled": COMPILED,
                                           "--record": (True,), "out": OUT_KINDS,
                                           "file": ("reel_lay.yaml", "jib_crane_mpc.yaml", "aframe_heave.yaml"),
                                           "problem": PROBLEM_KINDS}),
    "sweep": (("reel_lay.yaml", {"pipeline.segments": 4}), {"out": OUT_KINDS, "file": ("aframe_mpc.yaml",),
                                                            "problem": PROBLEM_KINDS}),
}
OLDER_NAMES = {"problem": ("p.yaml", *DEVICE_FILES), "out": ("--out",), "file": ("ocp ",),
               "--from": ("--from", "trajectories.csv"), "--compiled": ("--compiled",), "--record": ("--record",)}


def older_case(verb, choice):
    (name, changes), _ = OLDER[verb]

    def build(folder):
        data = problem_data(choice.get("file", name), **(changes if "file" not in choice else {}))
        problem = _problem(folder, choice.get("problem", "good"), data)
        argv = [verb, problem]
        if verb != "validate":
            argv += ["--out", _out(folder, choice.get("out", "new"), problem), "--no-plot"]
        for option, value in choice.items():
            if option == "--from":
                argv += ["--from", _from(folder, value)]
            elif option == "--compiled":
                argv += ["--compiled", _compiled(folder, value)]
            elif option == "--record":
                argv += ["--record"]
            elif option.startswith("--"):
                argv += [option, value]
        return argv + (["--no-progress"] if verb == "simulate" else [])
    label = ", ".join(f"{k} {v!r}"[:80] for k, v in choice.items()) or "good"
    names = tuple(n for k in choice for n in OLDER_NAMES.get(k, (k,)))
    return Case(verb, label, build, names)


def older_cases(verb):
    def generate(rng):
        dims = OLDER[verb][1]
        one = [{dim: v} for dim, values in dims.items() for v in values] + [{}]
        draws = []
        for _ in range(COMBINATIONS.get(verb, 15)):
            choice = {dim: rng.choice(values) for dim, values in dims.items() if rng.random() < 0.4}
            draws.append(choice)
        return [older_case(verb, c) for c in one + draws]
    return generate


GENERATORS = {"operability": operability_cases, "vessel": vessel_cases, "codegen": codegen_cases,
              "windows": windows_cases, "export-fmu": fmu_cases, **{verb: older_cases(verb) for verb in OLDER}}


# ----------------------------------------------------------------------------- running a case


def snapshot(folder):
    """{relative path: (kind, size, digest)} of everything under ``folder``, links not followed."""
    found = {}
    for root, dirs, files in os.walk(folder):
        for name in dirs + files:
            path = Path(root) / name
            info = path.lstat()
            kind = "link" if path.is_symlink() else "dir" if path.is_dir() else "fifo" if not path.is_file() else "file"
            digest = None
            if kind == "file" and info.st_size < 2**20:
                digest = hashlib.sha256(path.read_bytes()).hexdigest()
            found[str(path.relative_to(folder))] = (kind, info.st_size if kind == "file" else None, digest,
                                                    info.st_mtime_ns if kind == "file" else None)
    return found


def export_fmu_without_compiler(monkeypatch):
    """ocp export-fmu with the C compile left out (but for a compiler of the case's own) and
    each file's components built once."""
    from offshore_ocp.devices import REGISTRY
    from offshore_ocp.fmu import package
    compile_c = package.build

    def compile_left_out(c, sources, binary, compiler="cc"):
        """A compiler of the case's own runs; else the identifier is checked as the C compiler
        needs it and an empty library stands for the one it would build."""
        if FAKE_CC in str(compiler):
            return compile_c(c, sources, binary, compiler)
        assert C_IDENTIFIER.fullmatch(c.identifier), f"{c.identifier!r} is not a C identifier"
        Path(binary).write_bytes(b"")

    monkeypatch.setattr(package, "build", compile_left_out)
    for device in REGISTRY.values():
        if device.offers("fmu"):
            module, parts = device.module("fmu"), {}

            def components_once(cfg, name, controller="pid", build=module.components, parts=parts):
                key = (cfg.model_dump_json(), name, controller)
                if key not in parts:
                    parts[key] = build(cfg, name, controller)
                return parts[key]

            monkeypatch.setattr(module, "components", components_once)


@pytest.fixture
def stops(monkeypatch):
    """The expensive work of each verb raises Reached (export-fmu's: the C compile, left
    out); the RTI of a file, the FMU components of a file and the shipped hindcast are
    built and read once."""
    import offshore_ocp.cli_codegen as cli_codegen
    import offshore_ocp.cli_operability as cli_operability
    from offshore_ocp.analysis import hindcast, windows_run
    from offshore_ocp.control import codegen

    def reached(*args, **kwargs):
        raise Reached

    monkeypatch.setattr(cli_operability, "_executor", reached)
    run_windows = windows_run.run_windows

    def short_series_only(windows, series, table):
        if len(series.hs_m) > LONGEST_SERIES:
            raise Reached
        return run_windows(windows, series, table)

    monkeypatch.setattr(windows_run, "run_windows", short_series_only)
    import offshore_ocp.cli as cli
    from offshore_ocp.devices import REGISTRY
    monkeypatch.setattr(cli, "solver_options", reached)
    monkeypatch.setattr(cli, "cmd_report", reached)
    for device in REGISTRY.values():
        for verb, function in (("simulate", "simulate"), ("verify", "verify"), ("sweep", "sweep")):
            if device.offers(verb):
                monkeypatch.setattr(device.module(verb), function, reached)
    read_hindcast, shipped = hindcast.read_hindcast, []

    def shipped_once(path=None):
        if path is not None:
            return read_hindcast(path)
        if not shipped:
            shipped.append(read_hindcast())
        return shipped[0]

    monkeypatch.setattr(hindcast, "read_hindcast", shipped_once)
    monkeypatch.setattr(codegen, "write_sources", reached)
    monkeypatch.setattr(codegen, "build", reached)
    built = {}
    controller = cli_codegen.device_controller

    def once(cfg, path, device_offering, input_error, qp_solver=None):
        key = (cfg.model_dump_json(), qp_solver)
        if key not in built:
            built[key] = controller(cfg, path, device_offering, input_error, qp_solver)
        return built[key]

    monkeypatch.setattr(cli_codegen, "device_controller", once)
    export_fmu_without_compiler(monkeypatch)


def run_case(case, folder, capsys):
    """(how it ended, what went wrong or None)."""
    from offshore_ocp.cli import main
    folder.mkdir()
    argv = [str(a) for a in case.build(folder)]
    env = case.env(folder) if case.env else None
    saved = {k: os.environ.get(k) for k in env or {}}
    os.environ.update(env or {})
    before = snapshot(folder)

    def too_long(signum, frame):
        raise TimedOut

    previous = signal.signal(signal.SIGALRM, too_long)      # pytest-timeout's timer is put back after
    outer, _ = signal.setitimer(signal.ITIMER_REAL, CASE_SECONDS)
    start = time.perf_counter()
    try:
        code = main(argv)
    except Reached:
        code = "reached"
    except SystemExit as exit_:             # argparse's usage errors: the process's exit code
        code = exit_.code
    except BaseException as err:            # anything else out of main ends badly
        capsys.readouterr()
        return "badly", (f"past {CASE_SECONDS} s" if isinstance(err, TimedOut)
                         else f"{type(err).__name__} out of main: {err}")
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
        if outer:
            signal.setitimer(signal.ITIMER_REAL, max(outer - (time.perf_counter() - start), 1e-3))
    seconds = time.perf_counter() - start
    out, err = capsys.readouterr()
    changed = snapshot(folder) != before
    if "Traceback" in err or "internal error" in err:
        return "badly", err.strip()[-300:]
    if code == "reached" or code == 0:
        if code == "reached" and changed and case.verb in UNTOUCHED_UNTIL_WORK:
            return "badly", f"reached the work with the folder changed: {sorted(snapshot(folder))}"
        return "accepted", None
    if code != 2:
        return "badly", f"exit {code}: {err.strip()[-300:]}"
    if err.count("\n") != 1 or not err.startswith("error: "):
        return "badly", f"not one line: {err!r}"
    if changed:
        return "badly", f"refused, but the folder changed: {err.strip()}"
    if case.names and not any(name in err for name in case.names):
        return "badly", f"the line names none of {case.names}: {err.strip()}"
    return ("refused", None) if seconds < CASE_SECONDS else ("badly", f"{seconds:.0f} s")


@pytest.mark.parametrize("verb", sorted(GENERATORS))
def test_generated_command_lines_end_cleanly(verb, tmp_path, capsys, stops, record_property):
    cases = GENERATORS[verb](random.Random(f"{SEED} {verb}"))
    ends, problems = Counter(), []
    for i, case in enumerate(cases):
        end, problem = run_case(case, tmp_path / f"case{i}", capsys)
        ends[end] += 1
        if problem is not None:
            problems.append(f"{verb} case {i} ({case.label}): {problem}")
    with capsys.disabled():
        print(f"\nocp {verb}: {len(cases)} cases, {ends['refused']} refused cleanly, {ends['accepted']} accepted, "
              f"{ends['badly']} ended badly")
    record_property("cases", len(cases))
    for end in ("refused", "accepted", "badly"):
        record_property(end, ends[end])
    assert ends["refused"] > 0 and ends["accepted"] > 0
    assert not problems, f"{len(problems)} of {len(cases)} cases ended badly:\n" + "\n".join(problems[:40])
