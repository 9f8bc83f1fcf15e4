"""``ocp export-fmu --controller mpc`` (A-frame, jib crane): the MPC as sqp-rti on hpipm in an
FMU, its motion prediction as inputs. FMPy runs it on the loop's measurements and the file's
predictor's output per sample, and its commands equal the loop engine's real-time
iteration's (``control/rti_law.py``) to 1e-9 over 60 s; libcosim runs controller, plant and
the predictor's replay from OspSystemStructure.xml and the load's position equals the
engine's, ``ocp simulate``'s and ``ocp simulate --compiled``'s to 1e-9; a saved state rolls
back exactly; under valgrind (when the machine has it) its binary with hpipm inside is
instantiated, stepped, rolled back, reset and freed twice without a leak."""
import importlib
import shutil

import numpy as np
import pytest
import yaml
from conftest import problem_data
from valgrind_lifecycle import check_lifecycle

EQUAL = 1e-9
SECONDS = 60.0
needs_cc = pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler (cc) on this machine to build the FMU")


def _exported(tmp, shipped, stem):
    """(folder, problem file, config) of ``shipped`` shortened to 60 s, its MPC sqp-rti,
    exported with ``--controller mpc``."""
    from offshore_ocp.cli import _load, main
    problem = tmp / f"{stem}.yaml"
    problem.write_text(yaml.safe_dump(problem_data(shipped, **{"closed_loop.duration_s": SECONDS,
                                                               "closed_loop.mpc.solver": "sqp-rti"})))
    assert main(["export-fmu", str(problem), "--out", str(tmp / "fmu"), "--controller", "mpc"]) == 0
    out = tmp / "fmu"
    assert sorted(p.name for p in out.iterdir()) == ["OspSystemStructure.xml", "README.md", f"{stem}_controller.fmu",
                                                     f"{stem}_plant.fmu", f"{stem}_predictor.fmu"]
    from fmpy.validation import validate_fmu
    for part in ("controller", "plant", "predictor"):
        assert validate_fmu(str(out / f"{stem}_{part}.fmu")) == []
    return out, problem, _load(problem)


def _fmpy_commands(fmu, channels, n, T, commands):
    """FMPy's run of the controller FMU on ``channels`` (by input name, per period)."""
    from fmpy import read_model_description, simulate_fmu
    names = [v.name for v in read_model_description(str(fmu)).modelVariables if v.causality == "input"]
    signal = np.zeros(n, dtype=[("time", float)] + [(name, float) for name in names])
    signal["time"] = np.arange(n) * T
    for name in names:
        signal[name] = channels[name]
    result = simulate_fmu(str(fmu), stop_time=(n - 1) * T, step_size=T, output_interval=T, input=signal,
                          output=list(commands))
    return names, result


@pytest.mark.slow
@needs_cc
def test_fmpy_runs_the_mpc_as_the_engine_does(tmp_path):
    from offshore_ocp.devices.aframe.fmu import predictions, reference_run
    from offshore_ocp.devices.aframe.model import STATE_NAMES
    out, problem, cfg = _exported(tmp_path, "aframe_mpc.yaml", "rti")
    fmu = out / "rti_controller.fmu"
    T = cfg.closed_loop.period_s
    n = int(round(SECONDS / T))
    _, _, U, X, _ = reference_run(cfg, n, "mpc")
    channels = {**dict(zip(STATE_NAMES, X)), **predictions(cfg, n)}
    names, result = _fmpy_commands(fmu, channels, n, T, ["drum_acceleration"])
    assert len(names) == len(STATE_NAMES) + 6 * (1 + 30 + 1)     # delay 1, 30 intervals
    assert np.abs(U[0]).max() > 0.1
    assert np.abs(result["drum_acceleration"] - U[0]).max() <= EQUAL
    load_z = _cosimulated(out, ["load_z"], n)["load_z"]
    assert np.abs(load_z - X[STATE_NAMES.index("load_z")]).max() <= EQUAL
    assert X[STATE_NAMES.index("load_z")].std() > 1e-3
    assert np.abs(load_z - _simulated(problem, tmp_path, cfg, n, ["load_z"])["load_z"]).max() <= EQUAL
    compiled = _simulated(problem, tmp_path, cfg, n, ["load_z"], compiled=True)
    assert np.abs(load_z - compiled["load_z"]).max() <= EQUAL
    _check_roll_back(fmu, tmp_path, "load_z", -300.2, "drum_acceleration")
    if shutil.which("valgrind"):
        check_lifecycle(fmu, tmp_path, steps=20)


@pytest.mark.slow
@needs_cc
def test_fmpy_runs_the_jib_crane_mpc_as_the_engine_does(tmp_path):
    """The jib crane's: three drives, its prediction the vessel's six DOFs and their rates."""
    from offshore_ocp.devices.jib_crane.fmu import CONTROLS, predictions, reference_run
    from offshore_ocp.devices.jib_crane.model import STATE_NAMES
    out, problem, cfg = _exported(tmp_path, "jib_crane_mpc.yaml", "jib")
    fmu = out / "jib_controller.fmu"
    T = cfg.closed_loop.period_s
    n = int(round(SECONDS / T))
    _, _, U, X, _ = reference_run(cfg, n, "mpc")
    channels = {**dict(zip(STATE_NAMES, X)), **predictions(cfg, n)}
    names, result = _fmpy_commands(fmu, channels, n, T, CONTROLS)
    N = int(round(cfg.closed_loop.mpc.horizon_s / T))              # the horizon's intervals, one per period
    assert len(names) == len(STATE_NAMES) + 12 * (1 + N + 1)      # delay 1
    assert f"predicted_roll_rate_{N + 1}" in names and "predicted_surge_0" in names
    for i, name in enumerate(CONTROLS):
        assert np.abs(U[i]).max() > 1e-3, name                     # each drive works in this sea
        assert np.abs(result[name] - U[i]).max() <= EQUAL, name
    watched = ["load_x", "load_y", "load_z"]
    cosim = _cosimulated(out, watched, n)
    simulated = _simulated(problem, tmp_path, cfg, n, watched)
    compiled = _simulated(problem, tmp_path, cfg, n, watched, compiled=True)
    for name in watched:
        x = X[STATE_NAMES.index(name)]
        assert x.std() > 1e-3, name
        for other in (x, simulated[name], compiled[name]):
            assert np.abs(cosim[name] - other).max() <= EQUAL, name
    _check_roll_back(fmu, tmp_path, "load_z", cfg.jib_crane.load.depth, "drum_acceleration")
    if shutil.which("valgrind"):
        check_lifecycle(fmu, tmp_path, steps=20)


def _check_roll_back(fmu, tmp, name, value, command):
    """A saved state of the MPC (plan, multipliers, delay buffer) rolls back exactly."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave
    md = read_model_description(str(fmu))
    slave = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(fmu), str(tmp / "rollback")),
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="rollback")
    refs = {v.name: v.valueReference for v in md.modelVariables}
    T = float(md.defaultExperiment.stepSize)
    slave.instantiate()
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    slave.exitInitializationMode()

    def run(k0, level):
        commands = []
        for k in range(k0, k0 + 5):
            slave.setReal([refs[name]], [level + 0.01 * k])
            slave.doStep(k * T, T)
            commands.append(slave.getReal([refs[command]])[0])
        return commands

    run(0, value)
    saved = slave.getFMUstate()
    ahead = run(5, value)
    slave.setFMUstate(saved)
    assert run(5, value - 0.3) != ahead                        # another future, then back
    slave.setFMUstate(saved)
    assert run(5, value) == ahead
    slave.freeFMUstate(saved)
    slave.freeInstance()


def _simulated(problem, tmp, cfg, n, names, compiled=False):
    """{name: the output at t = 0 .. (n - 1) T} in what ``ocp simulate`` runs (sqp-rti in
    Python), or ``ocp simulate --compiled`` (the step ``ocp codegen`` generated, built and
    loaded back); taken from the run, not trajectories.csv (10 digits)."""
    from offshore_ocp.cli import main
    from offshore_ocp.control.compiled_mpc import load_compiled
    controller = importlib.import_module(f"offshore_ocp.devices.{cfg.device}.codegen").controller
    simulate = importlib.import_module(f"offshore_ocp.devices.{cfg.device}.simulate").simulate
    phases = None
    if compiled:
        assert main(["codegen", str(problem), "--out", str(tmp / "step"), "--build"]) == 0
        phases = load_compiled(tmp / "step", *controller(cfg))
    result, _ = simulate(cfg, "mpc", compiled=phases)
    S = cfg.closed_loop.substeps
    assert np.allclose(result.t[::S][:n], np.arange(n) * cfg.closed_loop.period_s)
    return {name: result.y[name][::S][:n] for name in names}


def _cosimulated(folder, names, n):
    """{name: the plant's output at t = 0 .. (n - 1) T} when libcosim runs OspSystemStructure.xml."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    log_output_level(CosimLogLevel.WARNING)
    ex = CosimExecution.from_osp_config_file(str(folder))
    series = CosimObserver.create_time_series()
    ex.add_observer(series)
    plant = ex.slave_index_from_instance_name("plant")
    refs = {v.name.decode(): v.reference for v in ex.slave_variables(plant)}
    for name in names:
        series.start_time_series(plant, refs[name], CosimVariableType.REAL)
    assert ex.step(n)
    found = {}
    for name in names:
        _, _, values = series.time_series_real_samples(plant, refs[name], 0, n + 1)
        assert len(values) == n
        found[name] = np.asarray(values)
    return found
