"""The jib crane's MPC (the real-time iteration) in the loop engine: stepped and compiled
runs of the one period Function agree, and a compiled operability case gives the numbers of
``ocp simulate``'s Python MpcController (the same graphs, limiter and predictions)."""
import numpy as np
import pytest
from conftest import problem_data

from offshore_ocp.analysis.cases import Case, with_sea_state
from offshore_ocp.control.loop_engine import run_compiled, run_stepped
from offshore_ocp.devices.jib_crane import operability
from offshore_ocp.devices.jib_crane.operability_names import STATISTICS
from offshore_ocp.io.config import parse_config

BLOCK = {"hs_m": [2.5], "tp_s": [9.0], "headings_deg": [150.0], "controllers": ["mpc"],
         "criteria": {"rms_load_error_3d_m": {"max": 0.05}}, "duration_s": 30.0}


def config(predictor="multistep"):
    data = problem_data("jib_crane_mpc.yaml", **{"closed_loop.settle_s": 10.0, "closed_loop.mpc.solver": "sqp-rti",
                                                 "closed_loop.mpc.predictor": predictor})
    data["operability"] = BLOCK
    return parse_config(data)


@pytest.mark.parametrize("predictor", ["multistep", "kalman", "autoregressive"])
def test_stepped_and_compiled_runs_of_the_jib_mpc_are_equal(predictor):
    cfg = with_sea_state(config(predictor), Case("mpc", 120.0, 9.0, 2.5, 2), 15.0)
    engine, _, plant, law = operability._build(cfg, "mpc", 150)
    x0, columns = operability._case_data(cfg, plant, law)
    fixed = plant.param_values[:len(operability.PARAM_NAMES)]
    acc0 = engine.initial_acc(x0, law.initial_state(), fixed, columns[:, 0])
    _, stepped = run_stepped(engine, acc0, fixed, columns)
    ((_, compiled),) = run_compiled(engine, acc0, fixed, [columns])
    scale = np.abs(stepped).max(axis=1, keepdims=True) + 1e-300
    assert np.all(np.abs(compiled - stepped) <= 1e-12 * scale)
    _, U, LOG, _ = engine.split(compiled)
    assert np.all(LOG[0] == 1.0) and np.abs(U).max() > 1e-3


@pytest.mark.slow
def test_the_compiled_jib_mpc_case_is_the_python_controllers_case():
    cfg = config()
    case = Case("mpc", 150.0, 9.0, 2.5, 1)
    (compiled,) = operability.run_cases(cfg, [case])
    reference, _ = operability.python_loop_case(cfg, case)
    for key in STATISTICS:
        assert compiled[key] == pytest.approx(reference[key], rel=1e-9, abs=1e-12), key
    assert compiled["solver_failures"] == 0.0


def test_a_budgeted_or_full_nlp_mpc_is_not_compiled():
    cfg = config()
    assert operability.compiles(cfg, "mpc")
    mpc = cfg.closed_loop.mpc
    for change in ({"max_step_ms": 5.0}, {"solver": "sqp"}):
        other = cfg.model_copy(update={"closed_loop": cfg.closed_loop.model_copy(
            update={"mpc": mpc.model_copy(update=change)})})
        assert not operability.compiles(other, "mpc")
