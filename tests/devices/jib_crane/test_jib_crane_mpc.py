"""The closed loop on the jib crane: the six-DOF input
against the symbolic motion, the inverse kinematics on it, the drives' limiter, and the
MPC, the feedforward + PID and the open-loop drive against a mismatched plant in an
irregular sea."""
import numpy as np
import pytest
from conftest import problem_data, run_cli

from offshore_ocp.control.drive_limits import clamped_acceleration
from offshore_ocp.control.mpc import RecedingHorizon
from offshore_ocp.devices.jib_crane import simulate as jib_crane_simulate
from offshore_ocp.devices.jib_crane.ik import ik_functions, quasi_static_drive_functions
from offshore_ocp.devices.jib_crane.model import jib_crane_model
from offshore_ocp.devices.jib_crane.problem import parameters
from offshore_ocp.io.config import parse_config
from offshore_ocp.motion import HarmonicSeries, VesselMotion
from offshore_ocp.motion.dof_input import NAMES, DofInput, interval_inputs
from offshore_ocp.motion.irregular import dof_kinematics

H = 0.1
W = 2 * np.pi / 8
# sines with zero phase: the vessel is at rest at t = 0, where both models put their rest geometry
MOTION = VesselMotion(**{dof: HarmonicSeries(0.0, (a,), (W * f,), (0.0,)) for dof, a, f in
                         (("surge", 0.5, 1.0), ("sway", 0.4, 1.3), ("heave", 1.2, 1.0),
                          ("roll", 0.05, 0.9), ("pitch", 0.06, 1.1), ("yaw", 0.03, 0.7))})


def config(name="jib_crane_mpc.yaml", **changes):
    return parse_config(problem_data(name, **changes))


def test_dof_input_reproduces_the_symbolic_motion():
    """Fed a six-DOF motion's values and rates at both ends of an interval, the input-fed
    crane's right-hand side equals the symbolically moved one at the nodes and, inside,
    within the Hermite interpolation error."""
    params = parameters(config("jib_crane_aux.yaml"))
    exact = jib_crane_model(params, MOTION)
    fed = jib_crane_model(params, DofInput(H))
    assert np.allclose(fed.rest.r_L0, exact.rest.r_L0, atol=1e-12)
    t0 = 4.0
    q, qd, _ = dof_kinematics(MOTION, [t0, t0 + H])
    p_fed = np.r_[exact.param_values, interval_inputs(q, qd)[:, 0]]
    x = exact.x0.copy()
    x[3:6] = [0.2, -0.1, 0.3]
    x[6:] = [0.1, 0.2, 0.05, 0.1, -0.05, 0.02]
    u = [0.3, -0.2, 0.1]
    for tau, tol in ((0.0, 1e-8), (H / 2, 1e-3), (H, 1e-8)):
        a = np.asarray(exact.rhs(t0 + tau, x, u, exact.param_values)).ravel()
        b = np.asarray(fed.rhs(tau, x, u, p_fed)).ravel()
        assert np.abs(a - b).max() < tol, tau


def test_start_state_hangs_the_load_under_the_moved_rope_end():
    """The fed model's start: the load displaced with D, moving with it, rope stretch as at
    rest (the static tension), so the plant starts without a jerk."""
    params = parameters(config())
    fed = jib_crane_model(params, DofInput(H))
    q, qd, _ = dof_kinematics(MOTION, [2.0, 2.0 + H])
    inputs = interval_inputs(q, qd)[:, 0]
    x0 = np.asarray(fed.rest.start_state(inputs)).ravel()
    values = fed.outputs(0.0, x0, np.zeros(3), np.r_[fed.param_values[:4], inputs])
    y = {n: float(v) for n, v in zip(fed.output_names, np.asarray(values).ravel())}
    assert y["rope_tension"] == pytest.approx(params.load_mass * params.gravity, rel=1e-9)
    D_rest = fed.rest.r_D0
    assert np.allclose([y["load_x"], y["load_y"]], [y["D_x"], y["D_y"]], atol=1e-12)
    assert y["load_z"] - fed.rest.r_L0[2] == pytest.approx(y["D_z"] - D_rest[2], abs=1e-12)


def test_inverse_kinematics_on_the_dof_input_matches_the_symbolic_motion():
    """The quasi-static IK (10.55) taking the DOFs as inputs gives the angles and rates of
    the IK on the symbolic motion at the same instant."""
    params = parameters(config("jib_crane_aux.yaml"))
    t = 3.3
    sol = quasi_static_drive_functions(params, MOTION, np.linspace(0.0, t, 34))
    residual, rate, _ = ik_functions(params, DofInput(H))
    q_, qd_, _ = dof_kinematics(MOTION, [t, t + H])
    inputs = interval_inputs(q_, qd_)[:, 0]
    q = np.zeros(3)
    for _ in range(30):
        g, J, _, _ = residual(0.0, q, inputs)
        q = q - np.linalg.solve(np.asarray(J), np.asarray(g).ravel())
    exact = np.array([sol["drum_angle"][-1], sol["theta"][-1], sol["gamma"][-1]])
    assert np.allclose(q, exact, atol=1e-9)
    rates = np.array([sol["drum_speed"][-1], sol["theta_rate"][-1], sol["gamma_rate"][-1]])
    assert np.allclose(np.asarray(rate(0.0, q, inputs)).ravel(), rates, atol=1e-8)


@pytest.mark.parametrize("start, speed", [(0.0, 0.0), (0.3, 0.35), (0.45, 0.1), (-0.49, -0.02), (0.6, 0.1)])
def test_limiter_brakes_before_the_angle_limit(start, speed):
    """Pushed at far more than its acceleration toward the limit and then away, a drive
    under the limiter never exceeds its acceleration, rate or (from a start it can still
    stop from) its angle; from outside the limit it comes back in."""
    T, accel, rate, angle = 0.1, 0.35, 0.35, 0.5
    x, v, worst = start, speed, 0.0
    for k in range(400):
        a = clamped_acceleration(10.0 if k < 200 else -10.0, v, T, rate, accel, x, angle)
        assert abs(a) <= accel + 1e-12
        x += v * T + a * T * T / 2
        v += a * T
        assert abs(v) <= rate + 1e-12
        if k > 30:
            worst = max(worst, abs(x))
    assert worst <= angle + 1e-9


def test_fatrop_with_a_gauss_newton_hessian_is_refused_by_name():
    cfg = config()
    model, _, params, _ = jib_crane_simulate.models(cfg)
    with pytest.raises(ValueError, match="hessian 'gauss-newton'.*fatrop"):
        RecedingHorizon(model, 3, 0.1, model.y["load_x"], NAMES, solver="fatrop", hessian="gauss-newton")
    # the device runs fatrop on the exact Hessian (its file asks for Gauss-Newton)
    assert jib_crane_simulate.receding_horizon(cfg, model, params, "fatrop").hessian == "exact"


@pytest.fixture(scope="module")
def runs():
    cfg = config(**{"closed_loop.duration_s": 40.0})
    rec = jib_crane_simulate.record(cfg)
    return {c: jib_crane_simulate.simulate(cfg, c, rec=rec)[1] for c in ("mpc", "pid", "open-loop")}


@pytest.mark.slow
def test_mpc_with_the_predictor_holds_the_load_in_the_irregular_sea(runs):
    """The MPC knows only the delayed, noisy MRU record (multistep predictor) and a nominal model
    of a plant 20 % softer and 10 % heavier; it holds the load's RMS error (3D) below 10 %
    of the idle drives' and keeps every drive limit and the rope taut."""
    mpc = runs["mpc"]
    assert mpc["predictor"] == "multistep"
    assert mpc["idle"]["rms_load_error_m"]["3d"] > 0.1
    assert mpc["error_ratio_to_idle"] < 0.1
    assert not mpc["limits_violated"]
    assert mpc["min_rope_tension_kN"] > 0
    assert mpc["failed_solves"] <= 3


@pytest.mark.slow
def test_feedforward_pid_and_the_open_loop_bound(runs):
    pid, ol = runs["pid"], runs["open-loop"]
    assert pid["error_ratio_to_idle"] < 0.1 and not pid["limits_violated"]
    # planned with the sea known and replayed: a bound both feedback loops stay above
    assert ol["error_ratio_to_idle"] < 0.2 * min(pid["error_ratio_to_idle"], runs["mpc"]["error_ratio_to_idle"])
    assert not ol["limits_violated"]


def test_ocp_simulate_runs_the_jib_crane(tmp_path, write_problem, capsys):
    path = write_problem(problem_data("jib_crane_mpc.yaml", **{"closed_loop.duration_s": 25.0}))
    code, out, err = run_cli(["simulate", path, "--controller", "pid", "--out", tmp_path / "o"], capsys)
    assert code == 0, err
    assert "ratio" in out
    assert {p.name for p in (tmp_path / "o").iterdir()} == {"summary.json", "trajectories.csv", "simulate.png"}
    bad = write_problem(problem_data("jib_crane_mpc.yaml", **{"limits.element_rate_deg_s": None}), "bad.yaml")
    code, _, err = run_cli(["simulate", bad, "--out", tmp_path / "b"], capsys)
    assert code == 2 and "limits.element_rate_deg_s" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "b").exists()
