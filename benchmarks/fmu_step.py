"""FMU step time: ``fmi2DoStep`` of the A-frame's controller and plant FMUs (``ocp export-fmu``
of problems/aframe_mpc.yaml: the feedforward + PID, the plant with 10 RK4 substeps per
0.1 s) called from C, from FMPy and from libcosim.

- ``C``: ``benchmarks/fmu_step_timer.c`` loads the binary and times each ``fmi2DoStep``
  (the reference: the FMU's own cost);
- ``FMPy``: ``FMU2Slave.doStep`` timed per call from Python (ctypes);
- ``libcosim``: the FMU alone as a slave of ``CosimExecution.from_step_size``, each
  ``step(1)`` timed (the master's bookkeeping included); and ``libcosim, both``: the two
  FMUs of ``OspSystemStructure.xml`` connected, per ``step(1)``.

Each run steps the file's 600 s (6000 steps) from its start values; median and p99 in
microseconds.
"""
import json
import shutil
import subprocess
import sys
import tempfile
import time
import zipfile
from pathlib import Path
from xml.etree import ElementTree as ET

import numpy as np
from _environment import arguments, environment, header_lines, load_average

ROOT = Path(__file__).resolve().parent.parent
PROBLEM = ROOT / "problems" / "aframe_mpc.yaml"
HEADERS = ROOT / "offshore_ocp" / "fmu" / "c" / "fmi2"
TIMER = Path(__file__).resolve().parent / "fmu_step_timer.c"
PERIOD = 0.1


def figures(times_us):
    t = np.sort(np.asarray(times_us, float))
    return {"median_us": float(np.median(t)), "p99_us": float(t[int(np.ceil(0.99 * t.size)) - 1]),
            "max_us": float(t[-1])}


def in_c(fmu, tmp, steps):
    with zipfile.ZipFile(fmu) as z:
        z.extractall(tmp / fmu.stem)
        guid = ET.fromstring(z.read("modelDescription.xml")).get("guid")
    timer = tmp / "fmu_step_timer"
    if not timer.exists():
        subprocess.run(["cc", "-O2", str(TIMER), f"-I{HEADERS}", "-o", str(timer), "-ldl", "-lm"], check=True)
    binary = tmp / fmu.stem / "binaries" / "linux64" / f"{fmu.stem}.so"
    out = subprocess.run([str(timer), str(binary), guid, str(PERIOD), str(steps)], capture_output=True, text=True,
                         check=True).stdout.split()
    return dict(zip(("median_us", "p99_us", "max_us"), map(float, out)))


def in_fmpy(fmu, tmp, steps):
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave
    md = read_model_description(str(fmu))
    slave = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(fmu), str(tmp / f"fmpy_{fmu.stem}")),
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="bench")
    slave.instantiate()
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    times = []
    for k in range(steps):
        t0 = time.perf_counter()
        slave.doStep(k * PERIOD, PERIOD)
        times.append((time.perf_counter() - t0) * 1e6)
    slave.terminate()
    slave.freeInstance()
    return figures(times)


def _stepped(ex, steps):
    times = []
    for _ in range(steps):
        t0 = time.perf_counter()
        ex.step(1)
        times.append((time.perf_counter() - t0) * 1e6)
    return figures(times)


def in_libcosim(fmu, steps):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimSlave import CosimLocalSlave
    ex = CosimExecution.from_step_size(int(round(PERIOD * 1e9)))        # nanoseconds
    ex.add_local_slave(CosimLocalSlave(str(fmu), "alone"))
    return _stepped(ex, steps)


def in_libcosim_both(folder, steps):
    from libcosimpy.CosimExecution import CosimExecution
    return _stepped(CosimExecution.from_osp_config_file(str(folder)), steps)


def measure(steps):
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level

    from offshore_ocp.cli import main
    log_output_level(CosimLogLevel.WARNING)
    rows = []
    with tempfile.TemporaryDirectory() as name:
        tmp = Path(name)
        assert main(["export-fmu", str(PROBLEM), "--out", str(tmp / "fmu")]) == 0
        for part in ("controller", "plant"):
            fmu = tmp / "fmu" / f"aframe_mpc_{part}.fmu"
            row = {"fmu": part, "C": in_c(fmu, tmp, steps), "FMPy": in_fmpy(fmu, tmp, steps),
                   "libcosim": in_libcosim(fmu, steps)}
            rows.append(row)
            print(json.dumps(row), flush=True)
        both = {"fmu": "controller + plant", "libcosim, both": in_libcosim_both(tmp / "fmu", steps)}
        rows.append(both)
        print(json.dumps(both), flush=True)
    return rows


def markdown(rows, env, total_s, steps):
    lines = ["# FMU step time: fmi2DoStep from C, FMPy and libcosim", "", *header_lines(env, total_s), "",
             __doc__.split("\n\n", 1)[1].strip(), "", f"{steps} steps per run.", "",
             "| FMU | called from | median [us] | p99 [us] | max [us] |", "|---|---|---|---|---|"]
    for r in rows:
        for where in ("C", "FMPy", "libcosim", "libcosim, both"):
            if where in r:
                f = r[where]
                lines.append(f"| {r['fmu']} | {where} | {f['median_us']:.1f} | {f['p99_us']:.1f} | {f['max_us']:.1f} |")
    return "\n".join(lines) + "\n"


def main(argv=None):
    args, command = arguments("fmu_step.py", __doc__, "600 steps instead of 6000", argv)
    if shutil.which("cc") is None:
        sys.exit("fmu_step.py: no C compiler (cc) to build the FMUs")
    steps = 600 if args.quick else 6000
    load_start, start = load_average(), time.perf_counter()
    rows = measure(steps)
    env = environment(command, load_start, load_average())
    out = Path(args.out_dir)
    name = "fmu_step_quick" if args.quick else "fmu_step"
    (out / f"{name}.json").write_text(json.dumps({"environment": env, "steps": steps, "rows": rows}, indent=2) + "\n")
    (out / f"{name}.md").write_text(markdown(rows, env, time.perf_counter() - start, steps))
    print(f"wrote {out / name}.md")


if __name__ == "__main__":
    main()
