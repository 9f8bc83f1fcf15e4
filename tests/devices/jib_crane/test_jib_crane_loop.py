"""Feedback control: offshore_ocp/control (PID, the loop engine stepped around it, jib crane loops of 10.3.5)."""
import math

import casadi as ca
import numpy as np
import pytest
from conftest import PROBLEMS, problem_data

from offshore_ocp import Model, load_problem
from offshore_ocp.control import PID
from offshore_ocp.control.pid import first_order_loop_reference
from offshore_ocp.control.stepped_loop import run_controller, stepped_engine
from offshore_ocp.devices import build_problem
from offshore_ocp.devices.jib_crane.drives import Feedforward
from offshore_ocp.devices.jib_crane.gains import drive_sensitivities
from offshore_ocp.devices.jib_crane.loop import JibCraneLoop, scaled_motion
from offshore_ocp.devices.jib_crane.model import JibCraneParameters, point_D
from offshore_ocp.io.config import parse_config

K, TAU = 2.0, 1.5          # first-order plant tau y' = -y + K u


def first_order_model():
    y, u = ca.SX.sym("y"), ca.SX.sym("u")
    return Model.from_casadi(y, u, (-y + K * u) / TAU, outputs={"y": y}, name="first_order")


def exact_first_order(pid, r, n, dt, y0=0.0):
    """The plant discretised exactly (zero-order hold), under the discrete controller."""
    a = math.exp(-dt / TAU)
    y, ys, us = y0, [], []
    for _ in range(n):
        u = pid.update(r, y)
        ys.append(y)
        us.append(u)
        y = a * y + K * (1 - a) * u
    return np.array(ys), np.array(us)


def engine_run(model, period, substeps, n, controller, delay_periods=0):
    """(fine grid, outputs on it, the measurement the controller saw per period) of a run of
    ``controller`` on ``model`` (global time, its first state measured) from rest."""
    engine = stepped_engine(model, period, substeps, model.x.names[:1], 0, (), delay_periods, fine=True)
    fixed, none = np.asarray(model.param_values, float), np.zeros((0, n))
    seen = []
    acc, out, _ = run_controller(engine, np.zeros(model.nx), fixed, none,
                                 lambda k, m: (seen.append(m[model.x.names[0]]), controller(k, m))[1])
    t, _, _, y = engine.fine_outputs(model, out, acc, fixed, none)
    return t, y, np.asarray(seen)


# ---- PID -------------------------------------------------------------------------------------
def test_p_step_response_matches_the_analytic_closed_loop():
    dt, kp, n = 0.01, 1.5, 600
    ys, _ = exact_first_order(PID(kp, dt=dt), 1.0, n, dt)
    np.testing.assert_allclose(ys, first_order_loop_reference(K, TAU, kp, dt, n), atol=1e-12)
    # the same loop through the loop engine (RK4, 10 steps a period) ...
    t, y, seen = engine_run(first_order_model(), dt, 10, n, (lambda pid: lambda k, m: [pid.update(1.0, m["y"])])(
        PID(kp, dt=dt)))
    np.testing.assert_allclose(seen, first_order_loop_reference(K, TAU, kp, dt, n), atol=1e-9)
    # ... and the continuous-time closed loop y = y_inf (1 - exp(-(1 + K kp) t / tau)),
    # which the sampled loop approaches to O(dt)
    y_inf = K * kp / (1 + K * kp)
    analytic = y_inf * (1 - np.exp(-(1 + K * kp) * t / TAU))
    assert np.max(np.abs(y["y"] - analytic)) < 2 * (1 + K * kp) * dt / TAU * y_inf
    assert abs(y["y"][-1] - y_inf) < 1e-6          # the P controller's steady-state error


def test_integral_removes_the_steady_state_error():
    dt, n = 0.01, 3000
    ys_p, _ = exact_first_order(PID(1.5, dt=dt), 1.0, n, dt)
    ys_pi, _ = exact_first_order(PID(1.5, ki=1.0, dt=dt), 1.0, n, dt)
    assert abs(1.0 - ys_p[-1] - 1 / (1 + K * 1.5)) < 1e-6
    assert abs(1.0 - ys_pi[-1]) < 1e-6


def overshoot(anti_windup, dt=0.01, n=4000, r=0.8):
    pid = PID(1.0, ki=2.0, dt=dt, u_min=-0.5, u_max=0.5, anti_windup=anti_windup)
    ys, us = exact_first_order(pid, r, n, dt)
    assert np.max(us) <= 0.5 and abs(ys[-1] - r) < 1e-3    # settles (u = r / K = 0.4 reachable)
    return (np.max(ys) - r) / r


def test_anti_windup_limits_overshoot_after_saturation():
    none = overshoot("none")
    back = overshoot("back-calculation")
    cond = overshoot("conditional")
    # measured: 22 % without anti-windup, 4.9 % back-calculation, 3.1 % conditional
    # integration (the unsaturated loop overshoots 15 %)
    assert none > 0.15                       # wound-up integral: a large overshoot
    assert back < 0.3 * none and cond < 0.3 * none


def test_derivative_acts_on_the_measurement_and_reset():
    pid = PID(2.0, kd=1.0, dt=0.1, derivative_filter=0.0)
    assert pid.update(0.0, 0.0) == 0.0
    assert pid.update(1.0, 0.0) == pytest.approx(2.0)         # set-point step: no derivative kick
    assert pid.update(1.0, 0.1) == pytest.approx(2.0 * 0.9 - 1.0 * 0.1 / 0.1)
    pid.reset()
    assert pid.update(1.0, 0.5) == pytest.approx(1.0)          # no previous measurement after reset


def test_measurement_delay():
    clock = Model.from_casadi(ca.SX.sym("clock"), ca.SX.sym("u"), ca.SX(1.0), name="clock")
    _, _, seen = engine_run(clock, 0.1, 2, 10, lambda k, m: [0.0], delay_periods=3)
    np.testing.assert_allclose(seen, [0.0, 0.0, 0.0, 0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6], atol=1e-12)
    with pytest.raises(ValueError, match="not a whole number of periods"):
        JibCraneLoop.from_ocp(load_problem(PROBLEMS / "jib_crane_aux.yaml"), period=0.1, delay=0.05)


# ---- the jib crane loops ---------------------------------------------------------------------
@pytest.mark.parametrize("slewing_deg", [0.0, 30.0])
def test_loop_signs_from_the_geometry(slewing_deg):
    params = JibCraneParameters(slewing_angle=math.radians(slewing_deg))
    motion = load_problem(PROBLEMS / "jib_crane_aux.yaml").setup.motion
    s = drive_sensitivities(params, motion)
    # by finite differences of r_D: tilting theta > 0 moves D outwards (+ radial), gamma > 0
    # along y' = -tangential (the jib-tip frame has z' down)
    fd = lambda th, ga: np.asarray(ca.evalf(point_D(params, motion, 0.0, th, ga))).ravel()
    h = 1e-6
    d_theta = (fd(h, 0.0) - fd(-h, 0.0)) / (2 * h)
    d_gamma = (fd(0.0, h) - fd(0.0, -h)) / (2 * h)
    assert s["radial"] @ d_theta == pytest.approx(params.element_length, rel=1e-6)
    assert s["tangential"] @ d_gamma == pytest.approx(-params.element_length, rel=1e-6)
    assert s["theta"] == pytest.approx(params.element_length)
    assert s["gamma"] == pytest.approx(-params.element_length)
    assert s["drum_angle"] > 0                  # hauling rope in (alpha > 0) raises the load


@pytest.fixture(scope="module")
def short_optimum():
    """IPOPT's optimal drives on a 5 s horizon (goal ~1e-10: a perfect feedforward)."""
    data = problem_data("jib_crane_aux.yaml")
    data["horizon_s"] = 5.0
    ocp = build_problem(parse_config(data))
    res = ocp.solve("ipopt", threads=2)
    assert res.objective < 1e-8
    return ocp, res


@pytest.mark.parametrize("kind", ["open-loop", "p", "pid"])
def test_zero_mismatch_with_perfect_feedforward_reproduces_the_open_loop(short_optimum, kind):
    ocp, res = short_optimum
    loop = JibCraneLoop.from_ocp(ocp)            # nominal sea: no mismatch
    x0 = np.array([res.x[n][0] for n in ocp.model.x.names])
    np.testing.assert_allclose(loop.initial_state(Feedforward.from_result(res)), x0, atol=1e-12)
    run = loop.run(Feedforward.from_result(res), kind, 5.0, x0=x0)
    R = run.result
    idx = np.array([np.argmin(np.abs(R.t - t)) for t in res.t])
    assert np.max(np.abs(R.t[idx] - res.t)) < 1e-9
    dev = np.max([np.abs(R.y[n][idx] - res.y[n]) for n in ("load_x", "load_y", "load_z")], axis=0)
    drives = np.max([np.abs(R.x[n][idx] - res.x[n]) for n in ("drum_angle", "theta", "gamma")], axis=0)
    # only RK4 at 2.5 ms vs the OCP's 25 ms without feedback (measured 2e-6 m); with feedback
    # the loops answer the optimum's own residual error (<= 5e-5 m, largest near the horizon's
    # end where the goal no longer weighs it): measured 2.5e-6 m before 4 s, 1.6e-4 m at 5 s
    interior = res.t <= 4.0
    assert dev[interior].max() < 2e-5
    assert dev.max() < (2e-5 if kind == "open-loop" else 1e-3)
    assert drives.max() < (1e-6 if kind == "open-loop" else 1e-3)


@pytest.fixture(scope="module")
def mismatched_runs():
    """The quasi-static IK drives (10.3.3) of the nominal sea on a sea 10 % larger, 20 s."""
    from offshore_ocp.devices.jib_crane.ik import IkDriveFunctions
    ocp = load_problem(PROBLEMS / "jib_crane_aux.yaml")
    ff = Feedforward.from_ik(IkDriveFunctions.solve(ocp.setup.parameters, ocp.setup.motion, 20.0))
    loop = JibCraneLoop.from_ocp(ocp, wave_scale=1.1)
    return loop, {kind: loop.run(ff, kind, 20.0) for kind in ("open-loop", "p", "pid")}


def test_plant_sea_is_scaled_and_target_is_nominal(mismatched_runs):
    loop, _ = mismatched_runs
    nominal = loop.nominal_motion
    assert loop.motion.heave.amplitudes[0] == pytest.approx(1.1 * nominal.heave.amplitudes[0])
    assert loop.motion.pitch.omegas == nominal.pitch.omegas
    np.testing.assert_allclose(loop.target, loop.nominal.rest.r_L0)
    assert np.linalg.norm(loop.plant.rest.r_L0 - loop.target) < 1e-3   # barely moves
    assert scaled_motion(nominal, 1.0) == nominal


def test_feedback_beats_feedforward_alone_on_a_larger_sea(mismatched_runs):
    _, runs = mismatched_runs
    ol, p, pid = (runs[k].metrics["20s"] for k in ("open-loop", "p", "pid"))
    # measured (20 s): RMS |e| 0.152 m open loop, 0.0715 m P, 0.0279 m PID; PID / open loop per
    # axis x 0.33, y 0.30, z 0.15, goal 0.034: the bounds leave about a factor 2 of margin
    assert pid["rms_norm_m"] < 0.35 * ol["rms_norm_m"]
    assert p["rms_norm_m"] < 0.8 * ol["rms_norm_m"]
    for axis in "xyz":
        assert pid["rms_m"][axis] < 0.6 * ol["rms_m"][axis]
    assert pid["goal"] < 0.15 * ol["goal"]
    # the rope stays taut and the drives within their limits
    for run in runs.values():
        assert run.metrics["20s"]["eta_min"] > 0.5
        for u in run.usage.values():
            assert u["peak_rate"] <= u["rate_limit"] * 1.01
            assert u["peak_acceleration"] <= u["acceleration_limit"] * (1 + 1e-9)
