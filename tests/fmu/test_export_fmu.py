"""``ocp export-fmu`` for the A-frame and the jib crane: the FMUs validate against FMI 2.0 (FMPy); the
controller FMU run by FMPy on the loop's measurement sequence gives the loop engine's
commands; controller + plant run by DNV's libcosim from OspSystemStructure.xml give the
engine's load trajectory over 60 s; bad input is refused with fmi2Error and a logged line;
a saved state rolls back exactly; bad command lines exit 2."""
import importlib
import shutil
import zipfile
from xml.etree import ElementTree as ET

import numpy as np
import pytest
import yaml
from conftest import problem_data
from conftest import run_cli as run

NO_CC = shutil.which("cc") is None
needs_cc = pytest.mark.skipif(NO_CC, reason="no C compiler (cc) on this machine to build the FMUs' binaries")
EQUAL = 1e-9
SECONDS = 60.0


DEVICES = {"aframe": "aframe_mpc.yaml", "jib_crane": "jib_crane_mpc.yaml"}


def device_module(cfg, name):
    return importlib.import_module(f"offshore_ocp.devices.{cfg.device}.{name}")


@pytest.fixture(scope="module", params=sorted(DEVICES))
def exported(request, tmp_path_factory):
    """(folder, problem file, config) of a device's 60 s sea exported by ``ocp export-fmu``
    (the FMUs are named heave_*)."""
    from offshore_ocp.cli import _load, main
    tmp = tmp_path_factory.mktemp(request.param)
    problem = tmp / "heave.yaml"
    problem.write_text(yaml.safe_dump(problem_data(DEVICES[request.param], **{"closed_loop.duration_s": SECONDS})))
    if NO_CC:
        pytest.skip("no C compiler (cc) on this machine to build the FMUs' binaries")
    assert main(["export-fmu", str(problem), "--out", str(tmp / "fmu")]) == 0
    return tmp / "fmu", problem, _load(problem)


@pytest.fixture(scope="module")
def reference(exported):
    """The loop engine's run of the file's PID and plant (what ocp operability compiles)."""
    _, _, cfg = exported
    n = int(round(SECONDS / cfg.closed_loop.period_s))
    return device_module(cfg, "fmu").reference_run(cfg, n)


@needs_cc
def test_fmus_validate_and_name_their_variables(exported):
    from fmpy.validation import validate_fmu
    out, _, cfg = exported
    assert sorted(p.name for p in out.iterdir()) == ["OspSystemStructure.xml", "README.md",
                                                     "heave_controller.fmu", "heave_plant.fmu"]
    for name in ("heave_controller.fmu", "heave_plant.fmu"):
        assert validate_fmu(str(out / name)) == []
        with zipfile.ZipFile(out / name) as z:
            files = set(z.namelist())
            assert {"sources/fmu.c", "sources/fmu_functions.c", "sources/fmi2Functions.h",
                    "sources/LICENSE_fmi2_headers.txt"} <= files
            assert f"binaries/linux64/{name[:-4]}.so" in files
            md = ET.fromstring(z.read("modelDescription.xml"))
        units = {v.get("name"): (v.get("causality"), v.find("Real").get("unit")) for v in md.iter("ScalarVariable")}
        if cfg.device == "jib_crane":
            controller = name.startswith("heave_controller")
            assert units["measured_heave_rate"] == ("input" if controller else "output", "m/s")
            assert units["measured_roll"] == ("input" if controller else "output", "rad")
            assert units["gamma_acceleration"] == ("output" if controller else "input", "rad/s2")
        elif name.startswith("heave_controller"):
            assert units["pulley_vz"] == ("input", "m/s") and units["pulley_az"] == ("input", "m/s2")
            assert units["drum_speed"] == ("input", "rad/s")
            assert units["drum_acceleration"] == ("output", "rad/s2")
            assert units["kp"][0] == "parameter" and "load_vz" not in units   # the PID does not read it
        else:
            assert units["drum_acceleration"] == ("input", "rad/s2")
            assert units["rope_tension"] == ("output", "N") and units["load_z"] == ("output", "m")


def _controller_inputs(fmu, cfg, reference):
    """FMPy's input signal: the measurements the engine's law was given, per period."""
    from fmpy import read_model_description
    SENSORS = device_module(cfg, "fmu").SENSORS
    STATE_NAMES = device_module(cfg, "model").STATE_NAMES
    _, _, U, X, S = reference
    names = [v.name for v in read_model_description(str(fmu)).modelVariables if v.causality == "input"]
    rows = {**dict(zip(STATE_NAMES, X)), **dict(zip(SENSORS, S))}
    n = X.shape[1]
    signal = np.zeros(n, dtype=[("time", float)] + [(name, float) for name in names])
    signal["time"] = np.arange(n) * cfg.closed_loop.period_s
    for name in names:
        signal[name] = rows[name]
    return signal


@needs_cc
def test_fmpy_runs_the_controller_as_the_engine_does(exported, reference):
    from fmpy import simulate_fmu
    out, _, cfg = exported
    fmu = out / "heave_controller.fmu"
    signal = _controller_inputs(fmu, cfg, reference)
    T, n = cfg.closed_loop.period_s, signal.size
    commands = [v.name for v in exported_outputs(fmu)]
    result = simulate_fmu(str(fmu), stop_time=(n - 1) * T, step_size=T, output_interval=T, input=signal,
                          output=commands)
    U = reference[2]
    assert result.size == n and np.abs(U).max() > 0.01        # the drives work in this sea
    for i, name in enumerate(commands):
        assert np.abs(result[name] - U[i]).max() <= EQUAL, name


def exported_outputs(fmu):
    from fmpy import read_model_description
    return [v for v in read_model_description(str(fmu)).modelVariables if v.causality == "output"]


@needs_cc
def test_libcosim_runs_controller_and_plant_as_the_engine_does(exported, reference):
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    out, _, cfg = exported
    STATE_NAMES = device_module(cfg, "model").STATE_NAMES
    log_output_level(CosimLogLevel.WARNING)
    ex = CosimExecution.from_osp_config_file(str(out))
    series = CosimObserver.create_time_series()
    ex.add_observer(series)
    plant = ex.slave_index_from_instance_name("plant")
    refs = {v.name.decode(): v.reference for v in ex.slave_variables(plant)}
    watched = ("load_x", "load_y", "load_z", "load_vz", "drum_speed")
    for name in watched:
        series.start_time_series(plant, refs[name], CosimVariableType.REAL)
    n = int(round(SECONDS / cfg.closed_loop.period_s))
    assert ex.step(n)
    _, _, _, X, _ = reference
    for name in watched:
        times, _, values = series.time_series_real_samples(plant, refs[name], 0, n + 1)
        assert len(values) == n                                # t = 0 .. 59.9 s
        assert np.allclose(np.asarray(times) * 1e-9, np.arange(n) * cfg.closed_loop.period_s)
        assert np.abs(np.asarray(values) - X[STATE_NAMES.index(name)]).max() <= EQUAL, name
    for name in ("load_x", "load_z"):                         # the load moves: the comparison is not trivial
        assert X[STATE_NAMES.index(name)].std() > 1e-3


def _slave(fmu_path, tmp):
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave
    md = read_model_description(str(fmu_path))
    slave = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(fmu_path), str(tmp)),
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="test")
    refs = {v.name: v.valueReference for v in md.modelVariables}
    return slave, refs


def _started(slave):
    slave.instantiate(loggingOn=False)
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    slave.exitInitializationMode()


@needs_cc
@pytest.mark.parametrize("exported", ["aframe"], indirect=True)     # the refusals are the wrapper's, shared
def test_bad_input_is_refused_with_a_logged_line(exported, tmp_path, capsys):
    from fmpy.fmi1 import FMICallException
    out, _, cfg = exported
    slave, refs = _slave(out / "heave_controller.fmu", tmp_path)
    _started(slave)
    T = cfg.closed_loop.period_s
    cases = [(lambda: slave.doStep(0.0, T / 2), "communication step 0.05"),
             (lambda: slave.setReal([refs["pulley_z"]], [1e9]), "pulley_z = 1e+09: outside"),
             (lambda: slave.setReal([refs["load_z"]], [float("nan")]), "load_z: NaN"),
             (lambda: slave.setReal([refs["kp"]], [-1.0]), "kp = -1: outside"),
             (lambda: slave.setReal([refs["drum_acceleration"]], [0.0]), "drum_acceleration: an output"),
             (lambda: slave.doStep(1.0, T), "currentCommunicationPoint 1")]
    for call, message in cases:
        capsys.readouterr()
        with pytest.raises(FMICallException):
            call()
        assert message in capsys.readouterr().out
    slave.doStep(0.0, T)                                       # still usable: nothing was taken
    assert np.isfinite(slave.getReal([refs["drum_acceleration"]])[0])
    slave.terminate()
    slave.freeInstance()


@needs_cc
def test_plant_refuses_to_step_past_its_sea(exported, tmp_path, capsys):
    from fmpy.fmi1 import FMICallException
    out, _, cfg = exported
    slave, _ = _slave(out / "heave_plant.fmu", tmp_path)
    _started(slave)
    T = cfg.closed_loop.period_s
    n = int(round(SECONDS / T))
    for k in range(n):
        slave.doStep(k * T, T)
    capsys.readouterr()
    with pytest.raises(FMICallException):
        slave.doStep(n * T, T)
    assert "the sea in this FMU ends at 60 s" in capsys.readouterr().out
    slave.freeInstance()


@needs_cc
def test_saved_state_rolls_back_and_reset_starts_again(exported, tmp_path):
    out, _, cfg = exported
    slave, refs = _slave(out / "heave_plant.fmu", tmp_path)
    _started(slave)
    T, z = cfg.closed_loop.period_s, [refs["load_z"], refs["rope_tension"]]

    def run(k0, steps, u):
        for k in range(k0, k0 + steps):
            slave.setReal([refs["drum_acceleration"]], [u / 10])
            slave.doStep(k * T, T)
        return slave.getReal(z)

    run(0, 5, 0.3)
    saved = slave.getFMUstate()
    ahead = run(5, 5, -0.2)
    slave.setFMUstate(saved)
    assert run(5, 5, 0.7) != ahead                             # another future, then back
    slave.setFMUstate(saved)
    assert run(5, 5, -0.2) == ahead
    serial = slave.serializeFMUstate(saved)
    slave.freeFMUstate(saved)
    slave.setFMUstate(slave.deSerializeFMUstate(serial))
    assert run(5, 5, -0.2) == ahead
    first = run(10, 3, 0.1)
    slave.reset()
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    run(0, 5, 0.3)
    run(5, 5, -0.2)
    assert run(10, 3, 0.1) == first                            # the same history, the same state
    slave.freeInstance()


@needs_cc
@pytest.mark.parametrize("exported", ["aframe"], indirect=True)     # the verb's refusals, checked once
def test_export_refusals(exported, write_problem, tmp_path, capsys):
    out, problem, cfg = exported
    code, _, err = run(["export-fmu", problem, "--out", out], capsys)
    assert code == 2 and "exists and is not an empty folder" in err
    code, _, err = run(["export-fmu", write_problem(problem_data("reel_lay.yaml")), "--out", tmp_path / "r"], capsys)
    assert code == 2 and "reel_lay has no FMU export" in err
    data = problem_data("aframe_mpc.yaml", **{"closed_loop.duration_s": 30.0, "closed_loop.delay_s": 0.0})
    code, _, err = run(["export-fmu", write_problem(data), "--out", tmp_path / "d"], capsys)
    assert code == 2 and "closed_loop.delay_s" in err and "at least one period" in err
    data = problem_data("jib_crane_mpc.yaml", **{"closed_loop.mpc.solver": "sqp-rti",
                                                 "closed_loop.mpc.qp_solver": "qrqp"})
    code, _, err = run(["export-fmu", write_problem(data), "--out", tmp_path / "q", "--controller", "mpc"], capsys)
    assert code == 2 and "closed_loop.mpc.qp_solver: qrqp" in err and "links hpipm" in err
    assert not any((tmp_path / d).exists() for d in ("d", "r", "q"))


@needs_cc
def test_a_tunable_parameter_is_the_file_changed(exported, reference):
    """A parameter set in the FMU (the A-frame's target_depth, the jib crane's z_kp) gives
    the engine's run of the file changed so."""
    from fmpy import simulate_fmu
    out, _, cfg = exported
    fmu = out / "heave_controller.fmu"
    if cfg.device == "aframe":
        name, other = "target_depth", cfg.model_copy(update={"target_depth": cfg.target_depth + 0.5})
        value = other.target_depth
    else:
        pid = cfg.closed_loop.pid.model_copy(update={"z_kp": cfg.closed_loop.pid.z_kp + 0.5})
        name, other = "z_kp", cfg.model_copy(update={"closed_loop": cfg.closed_loop.model_copy(update={"pid": pid})})
        value = pid.z_kp
    changed = device_module(cfg, "fmu").reference_run(other, reference[2].shape[1])
    signal = _controller_inputs(fmu, cfg, changed)
    T, n = cfg.closed_loop.period_s, signal.size
    result = simulate_fmu(str(fmu), stop_time=(n - 1) * T, step_size=T, output_interval=T, input=signal,
                          output=["drum_acceleration"], start_values={name: value})
    assert np.abs(result["drum_acceleration"] - changed[2][0]).max() <= EQUAL
    assert np.abs(changed[2][0] - reference[2][0]).max() > 1e-4      # the parameter matters


@pytest.mark.parametrize("stem, name", [("heave", "heave"), ("caf\u00e9", "caf"), ("-x", "x"), (".yaml", "yaml"),
                                        ("1st run", "fmu_1st_run"), ("a..b", "a_b"), ("\u0663", "fmu")])
def test_fmu_names_are_what_casadi_and_c_take(stem, name):
    """ASCII letters and digits, one underscore for each other run, a letter first: CasADi
    refuses two underscores in a row in a function name and C a non-ASCII letter."""
    import casadi as ca

    from offshore_ocp.cli_export_fmu import fmu_names
    assert fmu_names(stem) == name
    x = ca.SX.sym("x")
    ca.Function(f"{name}_plant_init", [x], [2 * x])
