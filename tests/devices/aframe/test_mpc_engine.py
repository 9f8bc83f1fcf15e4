"""The A-frame's laws in the loop engine (idle, the PID, the MPC as the real-time
iteration with each predictor): stepped and compiled runs of the one period Function
agree, and the compiled MPC gives the commands of the controller ``ocp simulate`` steps
from Python."""
import numpy as np
import pytest
from conftest import problem_data

from offshore_ocp.analysis.cases import Case
from offshore_ocp.control.command_laws import Idle
from offshore_ocp.control.loop_engine import run_compiled, run_stepped
from offshore_ocp.devices.aframe import operability
from offshore_ocp.devices.aframe.loop import engine_for, plant_model
from offshore_ocp.devices.aframe.simulate import mpc_law, pid_controller, scenario
from offshore_ocp.io.config import parse_config

BLOCK = {"hs_m": [1.0, 2.0], "tp_s": [8.0], "controllers": ["idle", "pid", "mpc"], "duration_s": 60.0,
         "criteria": {"load_heave_std_m": {"max": 0.05}}}


def config(predictor="multistep"):
    data = problem_data("aframe_mpc.yaml", operability=BLOCK)
    data["closed_loop"]["mpc"].update(solver="sqp-rti", predictor=predictor)
    return parse_config(data)


def case_engine(cfg, case):
    from offshore_ocp.analysis.cases import with_sea_state

    c = with_sea_state(cfg, case, cfg.operability.duration_s)
    sc = scenario(c)
    laws = {"idle": lambda: Idle(1), "pid": lambda: pid_controller(c, sc), "mpc": lambda: mpc_law(c, sc)}
    law = laws[case.controller]()
    plant = plant_model(sc)
    engine = engine_for(sc, plant, law)
    columns = operability._case_data(c, sc, law)
    fixed = plant.param_values[:3]
    return engine, engine.initial_acc(plant.x0, law.initial_state(), fixed, columns[:, 0]), fixed, columns


@pytest.mark.parametrize("controller", ["idle", "pid"])
def test_stepped_and_compiled_runs_of_idle_and_the_pid_are_equal(controller):
    """The same SX period Function evaluated period by period and under mapaccum: the
    same operations in the same order, the same floats."""
    engine, acc0, fixed, columns = case_engine(config(), Case(controller, 150.0, 9.0, 2.5, 3))
    columns = columns[:, :300]
    acc_stepped, stepped = run_stepped(engine, acc0, fixed, columns)
    ((acc_compiled, compiled),) = run_compiled(engine, acc0, fixed, [columns])
    assert np.array_equal(compiled, stepped) and np.array_equal(acc_compiled, acc_stepped)
    _, U, _, _ = engine.split(compiled)
    assert (np.abs(U[0]).max() > 0.01) == (controller == "pid")


@pytest.mark.parametrize("predictor", ["multistep", "kalman", "autoregressive"])
def test_stepped_and_compiled_runs_of_the_mpc_are_equal(predictor):
    cfg = config(predictor)
    engine, acc0, fixed, columns = case_engine(cfg, Case("mpc", 150.0, 9.0, 2.5, 3))
    columns = columns[:, :150]                       # 15 s: past the predictor's first refit
    _, stepped = run_stepped(engine, acc0, fixed, columns)
    ((_, compiled),) = run_compiled(engine, acc0, fixed, [columns])
    scale = np.abs(stepped).max(axis=1, keepdims=True) + 1e-300
    assert np.all(np.abs(compiled - stepped) <= 1e-12 * scale)
    _, U, LOG, _ = engine.split(compiled)
    assert np.all(LOG[0] == 1.0)                     # every QP solved
    assert np.abs(U[0]).max() > 0.01                 # the drum works


@pytest.mark.slow
def test_the_compiled_mpc_case_is_the_python_controllers_case():
    """Operability's compiled MPC against ocp simulate's MpcController on the same case: the
    same graphs and predictions, so the statistics agree to rounding."""
    cfg = config()
    case = Case("mpc", 180.0, 9.0, 2.5, 1)
    compiled = operability.run_cases(cfg, [case])[0]
    reference, _ = operability.python_loop_case(cfg, case)
    for name in operability.STATISTICS:
        a, b = compiled[name], reference[name]
        assert a == pytest.approx(b, rel=1e-9, abs=1e-9 * max(1.0, abs(b))), name
    assert compiled["efficiency_pct"] > 95.0 and compiled["solver_failures"] == 0


def test_a_file_whose_mpc_cannot_be_compiled_runs_it_in_python():
    cfg = config()
    assert operability.compiles(cfg, "mpc") and operability.compiles(cfg, "pid")
    budget = cfg.model_copy(update={"closed_loop": cfg.closed_loop.model_copy(
        update={"mpc": cfg.closed_loop.mpc.model_copy(update={"max_step_ms": 5.0})})})
    assert not operability.compiles(budget, "mpc")
    sqp = cfg.model_copy(update={"closed_loop": cfg.closed_loop.model_copy(
        update={"mpc": cfg.closed_loop.mpc.model_copy(update={"solver": "sqp"})})})
    assert not operability.compiles(sqp, "mpc")
