"""The A-frame's MPC as a real-time iteration: as good as the full SQP at a fraction of the
work, its phases reported apart, and the per-step budget that stops a solver in time."""
import pytest
from conftest import PROBLEMS, problem_data

from offshore_ocp.devices.aframe import simulate as aframe_simulate
from offshore_ocp.io.config import ConfigError, load_config, parse_config


def thirty_seconds(**mpc):
    cfg = load_config(PROBLEMS / "aframe_mpc.yaml")
    c = cfg.closed_loop
    return cfg.model_copy(update={"closed_loop": c.model_copy(update={
        "duration_s": 30.0, "mpc": c.mpc.model_copy(update=mpc)})})


@pytest.fixture(scope="module")
def mru():
    cfg = thirty_seconds()
    return aframe_simulate.mru_record(cfg, aframe_simulate.scenario(cfg))


@pytest.fixture(scope="module")
def full_sqp(mru):
    return aframe_simulate.simulate(thirty_seconds(), "mpc", "sqp", mru=mru)[1]


@pytest.mark.slow
def test_one_gauss_newton_iteration_per_sample_does_what_the_full_sqp_does(full_sqp, mru):
    _, s = aframe_simulate.simulate(thirty_seconds(), "mpc", "sqp-rti", mru=mru)
    assert s["solver"] == "sqp-rti" and s["qp_solver"] == "hpipm" and s["hessian"] == "gauss-newton"
    assert abs(s["efficiency"] - full_sqp["efficiency"]) < 0.005       # 0.5 points over 30 s
    assert s["failed_solves"] == 0 and not s["limits_violated"] and s["budget_cuts"] == 0
    for phase in ("preparation_time_ms", "feedback_time_ms"):
        assert 0 < s[phase]["median"] <= s[phase]["p99"] <= s[phase]["max"]
    assert s["iterations"]["median"] >= 1                              # the QP's own iterations


@pytest.mark.slow
def test_a_feedback_phase_past_the_budget_applies_the_prepared_plan(mru):
    _, s = aframe_simulate.simulate(thirty_seconds(max_step_ms=1e-6), "mpc", "sqp-rti", mru=mru)
    assert s["budget_cuts"] == s["periods"] == 300
    assert s["fallbacks_to_last_plan"] == 300 and not s["limits_violated"]
    # every command the prepared one, the late steps kept as the next linearisation point:
    # a controller one sample late, still stable (measured 89 % against 96 % uncut)
    assert s["efficiency"] > 0.85


@pytest.mark.slow
def test_the_sqp_stops_at_the_iteration_that_would_overrun(full_sqp, mru):
    _, s = aframe_simulate.simulate(thirty_seconds(max_step_ms=1e-6), "mpc", "sqp", mru=mru)
    assert s["budget_cuts"] > 0 and s["iterations"]["max"] == 1        # one iteration, then the clock
    assert full_sqp["iterations"]["max"] > 1
    _, roomy = aframe_simulate.simulate(thirty_seconds(max_step_ms=60000.0), "mpc", "sqp", mru=mru)
    assert roomy["budget_cuts"] == 0
    assert roomy["efficiency"] == pytest.approx(full_sqp["efficiency"], abs=2e-3)


@pytest.mark.slow
def test_ipopt_stops_itself_at_the_budget(mru):
    _, s = aframe_simulate.simulate(thirty_seconds(max_step_ms=1e-3), "mpc", "ipopt", mru=mru)
    assert s["budget_cuts"] > 0 and not s["limits_violated"]


@pytest.mark.parametrize("mpc, message", [
    ({"solver": "fatrop", "max_step_ms": 5.0}, "fatrop cannot be stopped"),
    ({"solver": "sqp", "qp_solver": "hpipm"}, "hpipm needs the stage layout"),
    ({"solver": "ipopt", "qp_solver": "osqp"}, "applies to solver sqp or sqp-rti"),
    ({"solver": "sqp-rti", "max_step_ms": 0.0}, "max_step_ms"),
    ({"solver": "sqp-rti", "qp_solver": "gurobi"}, "qp_solver"),
])
def test_solver_options_that_do_not_fit_are_refused(mpc, message):
    data = problem_data("aframe_mpc.yaml", **{f"closed_loop.mpc.{k}": v for k, v in mpc.items()})
    with pytest.raises(ConfigError, match=message):
        parse_config(data)
