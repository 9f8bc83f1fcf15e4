"""``ocp export-fmu --controller mpc`` (A-frame): the MPC as sqp-rti on hpipm in an FMU, its
motion prediction as inputs. FMPy runs it on the loop's measurements and the file's
predictor's output per sample, and its commands equal the loop engine's real-time
iteration's (``control/rti_law.py``) to 1e-9 over 60 s; libcosim runs controller, plant and
the predictor's replay from OspSystemStructure.xml and the load's height equals the
engine's, ``ocp simulate``'s and ``ocp simulate --compiled``'s to 1e-9; a saved state rolls
back exactly; under valgrind (when the machine
has it) its binary with hpipm inside is instantiated, stepped, rolled back, reset and freed
twice without a leak."""
import shutil

import numpy as np
import pytest
import yaml
from conftest import problem_data
from valgrind_lifecycle import check_lifecycle

EQUAL = 1e-9
SECONDS = 60.0


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler (cc) on this machine to build the FMU")
def test_fmpy_runs_the_mpc_as_the_engine_does(tmp_path):
    from fmpy import read_model_description, simulate_fmu
    from fmpy.validation import validate_fmu

    from offshore_ocp.cli import _load, main
    from offshore_ocp.devices.aframe.fmu import predictions, reference_run
    from offshore_ocp.devices.aframe.model import STATE_NAMES
    problem = tmp_path / "rti.yaml"
    problem.write_text(yaml.safe_dump(problem_data("aframe_mpc.yaml", **{"closed_loop.duration_s": SECONDS,
                                                                         "closed_loop.mpc.solver": "sqp-rti"})))
    assert main(["export-fmu", str(problem), "--out", str(tmp_path / "fmu"), "--controller", "mpc"]) == 0
    out = tmp_path / "fmu"
    assert sorted(p.name for p in out.iterdir()) == ["OspSystemStructure.xml", "README.md", "rti_controller.fmu",
                                                     "rti_plant.fmu", "rti_predictor.fmu"]
    fmu = out / "rti_controller.fmu"
    assert validate_fmu(str(fmu)) == [] and validate_fmu(str(out / "rti_predictor.fmu")) == []
    cfg = _load(problem)
    T = cfg.closed_loop.period_s
    n = int(round(SECONDS / T))
    _, _, U, X, _ = reference_run(cfg, n, "mpc")
    channels = {**dict(zip(STATE_NAMES, X)), **predictions(cfg, n)}
    names = [v.name for v in read_model_description(str(fmu)).modelVariables if v.causality == "input"]
    assert len(names) == len(STATE_NAMES) + 6 * (1 + 30 + 1)     # delay 1, 30 intervals
    signal = np.zeros(n, dtype=[("time", float)] + [(name, float) for name in names])
    signal["time"] = np.arange(n) * T
    for name in names:
        signal[name] = channels[name]
    result = simulate_fmu(str(fmu), stop_time=(n - 1) * T, step_size=T, output_interval=T, input=signal,
                          output=["drum_acceleration"])
    assert np.abs(U[0]).max() > 0.1
    assert np.abs(result["drum_acceleration"] - U[0]).max() <= EQUAL
    load_z = _cosimulated(out, "load_z", n)
    assert np.abs(load_z - X[STATE_NAMES.index("load_z")]).max() <= EQUAL
    assert X[STATE_NAMES.index("load_z")].std() > 1e-3
    assert np.abs(load_z - _simulated(problem, tmp_path, cfg, n)).max() <= EQUAL
    assert np.abs(load_z - _simulated(problem, tmp_path, cfg, n, compiled=True)).max() <= EQUAL
    _check_roll_back(fmu, tmp_path)
    if shutil.which("valgrind"):
        check_lifecycle(fmu, tmp_path, steps=20)


def _check_roll_back(fmu, tmp):
    """A saved state of the MPC (plan, multipliers, delay buffer) rolls back exactly."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave
    md = read_model_description(str(fmu))
    slave = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(fmu), str(tmp / "rollback")),
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="rollback")
    refs = {v.name: v.valueReference for v in md.modelVariables}
    slave.instantiate()
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    slave.exitInitializationMode()

    def run(k0, depth):
        commands = []
        for k in range(k0, k0 + 5):
            slave.setReal([refs["load_z"]], [depth + 0.01 * k])
            slave.doStep(k * 0.1, 0.1)
            commands.append(slave.getReal([refs["drum_acceleration"]])[0])
        return commands

    run(0, -300.2)
    saved = slave.getFMUstate()
    ahead = run(5, -300.2)
    slave.setFMUstate(saved)
    assert run(5, -300.5) != ahead                             # another future, then back
    slave.setFMUstate(saved)
    assert run(5, -300.2) == ahead
    slave.freeFMUstate(saved)
    slave.freeInstance()


def _simulated(problem, tmp, cfg, n, compiled=False):
    """The load's height at t = 0 .. (n - 1) T in what ``ocp simulate`` runs (sqp-rti in
    Python), or ``ocp simulate --compiled`` (the step ``ocp codegen`` generated, built and
    loaded back); taken from the run, not trajectories.csv (10 digits)."""
    from offshore_ocp.cli import main
    from offshore_ocp.control.compiled_mpc import load_compiled
    from offshore_ocp.devices.aframe.codegen import controller
    from offshore_ocp.devices.aframe.simulate import simulate
    phases = None
    if compiled:
        assert main(["codegen", str(problem), "--out", str(tmp / "step"), "--build"]) == 0
        phases = load_compiled(tmp / "step", *controller(cfg))
    result, _ = simulate(cfg, "mpc", compiled=phases)
    S = cfg.closed_loop.substeps
    assert np.allclose(result.t[::S][:n], np.arange(n) * cfg.closed_loop.period_s)
    return result.y["load_z"][::S][:n]


def _cosimulated(folder, name, n):
    """The plant's ``name`` at t = 0 .. (n - 1) T when libcosim runs OspSystemStructure.xml."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    log_output_level(CosimLogLevel.WARNING)
    ex = CosimExecution.from_osp_config_file(str(folder))
    series = CosimObserver.create_time_series()
    ex.add_observer(series)
    plant = ex.slave_index_from_instance_name("plant")
    ref = {v.name.decode(): v.reference for v in ex.slave_variables(plant)}[name]
    series.start_time_series(plant, ref, CosimVariableType.REAL)
    assert ex.step(n)
    _, _, values = series.time_series_real_samples(plant, ref, 0, n + 1)
    assert len(values) == n
    return np.asarray(values)
