"""The jib crane's laws in the loop engine: stepped and compiled runs of the one period
Function agree (idle drives, feedforward + PID, the MPC's real-time iteration with each
predictor), ``ocp simulate``'s idle and PID runs keep their reference figures, and a
compiled operability case gives the numbers of ``ocp simulate``'s Python MpcController
(the same graphs, limiter and predictions)."""
import numpy as np
import pytest
from conftest import problem_data

from offshore_ocp.analysis.cases import Case, with_sea_state
from offshore_ocp.control.command_laws import Idle
from offshore_ocp.control.loop_engine import run_compiled, run_stepped
from offshore_ocp.devices.jib_crane import operability
from offshore_ocp.devices.jib_crane.closed_loop import run as run_loop
from offshore_ocp.devices.jib_crane.operability_names import STATISTICS
from offshore_ocp.devices.jib_crane.simulate import models, pid_law, record, simulate
from offshore_ocp.io.config import parse_config

# drive limits that bind (rates, accelerations, the element braked before 3 deg), a
# derivative on the horizontal loops, the z low-pass and a two-period delay
STRESSED = {"limits.rope_speed": 0.25, "limits.rope_acceleration": 0.5, "limits.element_angle_deg": 3.0,
            "limits.element_rate_deg_s": 2.0, "limits.element_acceleration_deg_s2": 3.0,
            "closed_loop.delay_s": 0.2, "closed_loop.pid.horizontal_kd": 0.3,
            "closed_loop.pid.z_filter_rad_s": 4.0}
# ocp simulate on jib_crane_mpc.yaml for 30 s (settle 10 s), computed by the feedforward +
# PID (its Newton steps solved by CasADi's QR) and the idle drives of the fed loop: (RMS
# load error x, y, z, 3D, largest error) in m
REFERENCE = {"idle": (0.0706140668374157, 0.08719188628328035, 0.3045229709414665, 0.32453506944546495,
                      0.5852235789510429),
             "pid": (0.024566916741883518, 0.0048702332385004475, 0.010728910354410348, 0.027246322456306003,
                     0.06041157300452662)}
# the Newton step's 3 x 3 solve by QR or by LAPACK's LU differs in its last bits, which move
# the PID's figures through the stable loop by 5e-14 relative (measured; the 600 s run of
# the file by 7e-14): the bound leaves two orders of room
PID_RTOL = 1e-11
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
    fixed, acc0, columns = operability._case_data(cfg, plant, law, engine)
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


def short(**changes):
    return parse_config(problem_data("jib_crane_mpc.yaml", **{"closed_loop.duration_s": 30.0,
                                                              "closed_loop.settle_s": 10.0, **changes}))


@pytest.mark.parametrize("controller, changes", [("idle", {}), ("pid", {}), ("pid", STRESSED)],
                         ids=["idle", "pid", "pid-limits-bind"])
def test_stepped_and_compiled_runs_of_idle_and_pid_are_equal(controller, changes):
    cfg = short(**changes)
    _, plant, nominal, _ = models(cfg)
    law = Idle(3) if controller == "idle" else pid_law(cfg, nominal)
    rec = record(cfg)
    _, U_s, y_s, log_s, _ = run_loop(cfg, plant, rec, law)
    _, U_c, y_c, log_c, _ = run_loop(cfg, plant, rec, law, compiled=True)
    assert np.array_equal(U_s, U_c) and np.array_equal(log_s, log_c)
    for name in y_s:
        assert np.array_equal(y_s[name], y_c[name]), name
    if changes:                 # the limiter's branches were taken
        assert np.abs(U_s[:, 1]).max() == pytest.approx(np.radians(3.0), rel=1e-12)
    elif controller == "pid":
        assert np.abs(U_s).max() > 1e-3 and log_s.sum() == 0


def test_the_mru_record_of_a_sample_does_not_depend_on_the_mpc_horizon():
    """The record runs a horizon past the end, so its length follows the MPC's horizon; the
    noise of each sample, and so every controller's figures, must not."""
    a, b = record(short(**{"closed_loop.mpc.horizon_s": 2.0})), record(short(**{"closed_loop.mpc.horizon_s": 6.0}))
    n = a.t.size
    assert b.t.size > n
    for mine, longer in zip(a.measured, b.measured):
        assert np.array_equal(mine, longer[:n])


@pytest.mark.parametrize("controller", ["idle", "pid"])
def test_ocp_simulate_keeps_its_idle_and_pid_figures(controller):
    _, s = simulate(short(), controller)
    e = s["rms_load_error_m"]
    got = (e["x"], e["y"], e["z"], e["3d"], s["max_load_error_m"])
    if controller == "idle":                # digit for digit
        assert got == REFERENCE["idle"]
    else:
        assert got == pytest.approx(REFERENCE["pid"], rel=PID_RTOL, abs=0)
        assert s["newton_failures"] == 0 and not s["limits_violated"]
    _, compiled = simulate(short(), controller, loop="compiled")
    assert compiled["rms_load_error_m"] == e and compiled["max_load_error_m"] == s["max_load_error_m"]


def test_ocp_simulates_mpc_stepped_and_compiled_alike():
    """sqp-rti stepped between the engine's periods (the Python MpcController, its solver
    timed) and compiled as a law of the engine: the same graphs, limiter and predictions."""
    cfg = short(**{"closed_loop.mpc.solver": "sqp-rti"})
    _, stepped = simulate(cfg, "mpc")
    _, compiled = simulate(cfg, "mpc", loop="compiled")
    assert compiled["error_ratio_to_idle"] == pytest.approx(stepped["error_ratio_to_idle"], rel=1e-9)
    assert compiled["rms_load_error_m"] == pytest.approx(stepped["rms_load_error_m"], rel=1e-9)
    assert compiled["failed_solves"] == stepped["failed_solves"] == 0
    assert compiled["largest_limiter_correction"] == pytest.approx(stepped["largest_limiter_correction"],
                                                                   rel=1e-6, abs=1e-12)
    assert stepped["error_ratio_to_idle"] < 0.2 and "solve_time_ms" in stepped
