"""FMU step time: ``fmi2DoStep`` of the A-frame's FMUs (``ocp export-fmu`` of
problems/aframe_mpc.yaml: the feedforward + PID, the MPC as sqp-rti on hpipm, the plant
with 10 RK4 substeps per 0.1 s) called from C, from FMPy and from libcosim, against the
replay program of ``ocp codegen`` (the same real-time iteration, called as a library).

- ``C``: ``benchmarks/fmu_step_timer.c`` loads the binary and times each ``fmi2DoStep``
  (the FMU's own cost);
- ``FMPy``: ``FMU2Slave.doStep`` timed per call from Python (ctypes);
- ``libcosim``: the FMU alone as a slave of ``CosimExecution.from_step_size``, each
  ``step(1)`` timed (the master's bookkeeping included); ``libcosim, all``: the FMUs of
  ``OspSystemStructure.xml`` connected, per ``step(1)``;
- ``C replay (ocp codegen)``: the MPC's preparation + feedback per sample in ``replay``
  on the record of ``ocp simulate --solver sqp-rti --record`` (its own timer; the sum of
  the two medians and of the two p99s).

The PID and the plant step from their start values; the MPC's FMU gets, before each step,
the loop's states and the file's predictor's output (as in the co-simulation), the same
run ``replay`` gets. Median and p99 in microseconds.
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

from .harness import arguments, environment, header_lines, load_average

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


def in_c_with_inputs(fmu, tmp, steps, rows):
    path = tmp / f"{fmu.stem}_inputs.txt"
    np.savetxt(path, rows, fmt="%.17g")
    with zipfile.ZipFile(fmu) as z:
        z.extractall(tmp / fmu.stem)
        guid = ET.fromstring(z.read("modelDescription.xml")).get("guid")
    timer = tmp / "fmu_step_timer"
    if not timer.exists():
        subprocess.run(["cc", "-O2", str(TIMER), f"-I{HEADERS}", "-o", str(timer), "-ldl", "-lm"], check=True)
    binary = tmp / fmu.stem / "binaries" / "linux64" / f"{fmu.stem}.so"
    out = subprocess.run([str(timer), str(binary), guid, str(PERIOD), str(steps), str(path), str(rows.shape[1])],
                         capture_output=True, text=True, check=True).stdout.split()
    return dict(zip(("median_us", "p99_us", "max_us"), map(float, out)))


def in_fmpy(fmu, tmp, steps, rows=None):
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave
    md = read_model_description(str(fmu))
    slave = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(fmu), str(tmp / f"fmpy_{fmu.stem}")),
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="bench")
    slave.instantiate()
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    refs = list(range(rows.shape[1])) if rows is not None else []
    if rows is not None:
        slave.setReal(refs, list(rows[0]))
    slave.exitInitializationMode()
    times = []
    for k in range(steps):
        if rows is not None:
            slave.setReal(refs, list(rows[k]))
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


def mpc_inputs(fmu, steps):
    """The MPC FMU's inputs per step (rows): the loop's states and the predictor's output."""
    from fmpy import read_model_description

    from offshore_ocp.devices.aframe.fmu import predictions, reference_run
    from offshore_ocp.devices.aframe.model import STATE_NAMES
    from offshore_ocp.io.config import load_config
    cfg = load_config(PROBLEM)
    _, _, _, X, _ = reference_run(cfg, steps, "mpc")
    channels = {**dict(zip(STATE_NAMES, X)), **predictions(cfg, steps)}
    names = [v.name for v in read_model_description(str(fmu)).modelVariables if v.causality == "input"]
    return np.column_stack([channels[n] for n in names])


def replay_times(tmp, steps):
    """(preparation + feedback) median and p99 of ocp codegen's replay, us."""
    import yaml

    from offshore_ocp.cli import main
    data = yaml.safe_load(PROBLEM.read_text())
    data["closed_loop"].update(duration_s=steps * PERIOD, settle_s=min(20.0, steps * PERIOD / 2))
    data["closed_loop"]["mpc"]["solver"] = "sqp-rti"
    problem = tmp / "aframe_rti.yaml"
    problem.write_text(yaml.safe_dump(data))
    assert main(["simulate", str(problem), "--record", "--out", str(tmp / "rec"), "--no-plot", "--no-progress"]) == 0
    assert main(["codegen", str(problem), "--out", str(tmp / "step"), "--build"]) == 0
    done = subprocess.run([str(tmp / "step" / "replay"), str(tmp / "rec" / "controller_record.txt")],
                          capture_output=True, text=True, check=True)
    phases = {}
    for line in done.stderr.splitlines():
        if line.startswith(("preparation:", "feedback:")):
            name, rest = line.split(":", 1)
            numbers = [float(w) for w in rest.replace(",", " ").split() if w.replace(".", "", 1).isdigit()]
            phases[name] = numbers                             # median, p99, max
    return {"median_us": phases["preparation"][0] + phases["feedback"][0],
            "p99_us": phases["preparation"][1] + phases["feedback"][1],
            "max_us": phases["preparation"][2] + phases["feedback"][2]}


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
        both = {"fmu": "controller + plant", "libcosim, all": in_libcosim_both(tmp / "fmu", steps)}
        rows.append(both)
        print(json.dumps(both), flush=True)
        assert main(["export-fmu", str(PROBLEM), "--out", str(tmp / "mpc"), "--controller", "mpc"]) == 0
        fmu = tmp / "mpc" / "aframe_mpc_controller.fmu"
        inputs = mpc_inputs(fmu, steps)
        row = {"fmu": "MPC controller (sqp-rti)", "C": in_c_with_inputs(fmu, tmp, steps, inputs),
               "FMPy": in_fmpy(fmu, tmp, steps, inputs), "C replay (ocp codegen)": replay_times(tmp, steps)}
        rows.append(row)
        print(json.dumps(row), flush=True)
        row = {"fmu": "MPC + plant + predictor", "libcosim, all": in_libcosim_both(tmp / "mpc", steps)}
        rows.append(row)
        print(json.dumps(row), flush=True)
    return rows


def markdown(rows, env, total_s, steps):
    lines = ["# FMU step time: fmi2DoStep from C, FMPy and libcosim", "", *header_lines(env, total_s), "",
             __doc__.split("\n\n", 1)[1].strip(), "", f"{steps} steps per run.", "",
             "| FMU | called from | median [us] | p99 [us] | max [us] |", "|---|---|---|---|---|"]
    for r in rows:
        for where in ("C", "FMPy", "libcosim", "libcosim, all", "C replay (ocp codegen)"):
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
