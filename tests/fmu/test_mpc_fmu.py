"""``ocp export-fmu --controller mpc`` (A-frame): the MPC as sqp-rti on hpipm in an FMU, its
motion prediction as inputs. FMPy runs it on the loop's measurements and the file's
predictor's output per sample, and its commands equal the loop engine's real-time
iteration's (``control/rti_law.py``) to 1e-9 over 60 s; under valgrind (when the machine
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
    assert sorted(p.name for p in out.iterdir()) == ["README.md", "rti_controller.fmu", "rti_plant.fmu"]
    fmu = out / "rti_controller.fmu"
    assert validate_fmu(str(fmu)) == []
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
    if shutil.which("valgrind"):
        check_lifecycle(fmu, tmp_path, steps=20)
