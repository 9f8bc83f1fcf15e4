"""The jib crane's laws against what they compute: the IK feedforward against the inverse
kinematics solved to convergence on the exact motion, and the drive limiter's bounds, hit
exactly and never exceeded (the PID period: ``tests/core/test_pid_law.py``)."""
import casadi as ca
import numpy as np
import pytest
from conftest import problem_data

from offshore_ocp.devices.jib_crane.feedforward import SENSORS, IkFeedforward
from offshore_ocp.devices.jib_crane.ik import quasi_static_drive_functions
from offshore_ocp.devices.jib_crane.limiter import DriveLimiter
from offshore_ocp.devices.jib_crane.problem import parameters
from offshore_ocp.io.config import parse_config
from offshore_ocp.motion import HarmonicSeries, VesselMotion
from offshore_ocp.motion.dof_input import DofInput
from offshore_ocp.motion.irregular import dof_kinematics

T = 0.1
W = 2 * np.pi / 8
# sines with zero phase: the vessel is at rest at t = 0, where the IK starts from q = 0
MOTION = VesselMotion(**{dof: HarmonicSeries(0.0, (a,), (W * f,), (0.0,)) for dof, a, f in
                         (("surge", 0.5, 1.0), ("sway", 0.4, 1.3), ("heave", 1.2, 1.0),
                          ("roll", 0.05, 0.9), ("pitch", 0.06, 1.1), ("yaw", 0.03, 0.7))})


def config(**changes):
    return parse_config(problem_data("jib_crane_mpc.yaml", **changes))


def feedforward_function(params):
    ff = IkFeedforward(params, DofInput(T))
    lag, sensors, q_prev = ca.SX.sym("lag"), ca.SX.sym("sensors", len(SENSORS)), ca.SX.sym("q", 3)
    q, v, failed = ff(lag, dict(zip(SENSORS, ca.vertsplit(sensors))), q_prev)
    return ca.Function("ff", [lag, sensors, q_prev], [q, v, failed])


def test_the_ik_feedforward_follows_the_converged_inverse_kinematics():
    """Fed the exact DOFs sample by sample, three Newton steps from the last angles give the
    angles and rates of the IK solved to 1e-12 m on the exact motion (10.55)."""
    params = parameters(config())
    times = np.arange(0.0, 12.0 + T / 2, T)
    exact = quasi_static_drive_functions(params, MOTION, times, tol=1e-12)
    ff = feedforward_function(params)
    values, rates, _ = dof_kinematics(MOTION, times)
    q = np.zeros(3)
    for k in range(times.size):
        q, v, failed = (np.asarray(a).ravel() for a in ff(0.0, np.r_[values[:, k], rates[:, k]], q))
        assert failed[0] == 0.0
        np.testing.assert_allclose(q, [exact[n][k] for n in ("drum_angle", "theta", "gamma")], rtol=0, atol=1e-10)
        np.testing.assert_allclose(v, [exact[n][k] for n in ("drum_speed", "theta_rate", "gamma_rate")],
                                   rtol=0, atol=1e-9)
    assert np.abs(exact["theta"]).max() > 0.01            # the drives do move


def test_the_ik_feedforward_keeps_its_angles_when_newton_fails():
    ff = feedforward_function(parameters(config()))
    q_prev = np.array([0.01, -0.02, 0.03])
    q, _, failed = ff(0.0, np.full(len(SENSORS), np.nan), q_prev)
    assert float(failed) == 1.0 and np.array_equal(np.asarray(q).ravel(), q_prev)


def limiter_and_limits():
    cfg = config()
    limiter = DriveLimiter(cfg, parameters(cfg))
    return limiter.function(), limiter.limits, limiter.angle


def states(**named):
    from offshore_ocp.devices.jib_crane.model import STATE_NAMES
    return np.array([named.get(n, 0.0) for n in STATE_NAMES])


def test_the_limiter_hits_the_acceleration_and_rate_limits_exactly():
    limit, ((drum_rate, drum_accel), (rate, accel), _), _ = limiter_and_limits()
    u = np.asarray(limit(states(), [100.0, -100.0, 0.5 * accel])).ravel()
    assert u[0] == drum_accel and u[1] == -accel and u[2] == 0.5 * accel
    # a third of a period's acceleration from the rate limit: the rate is reached, not passed
    speed = drum_rate - accel * T / 3
    u = np.asarray(limit(states(drum_speed=speed, theta_rate=-(rate - accel * T / 3)), [100.0, -100.0, 0.0])).ravel()
    assert speed + float(u[0]) * T == pytest.approx(drum_rate, rel=1e-15)
    assert float(u[1]) == pytest.approx(-accel / 3, rel=1e-12)


@pytest.mark.parametrize("push", [1.0, -1.0])
def test_the_limiter_brakes_theta_onto_the_angle_limit(push):
    """theta pushed at 100 times its acceleration limit: it comes to rest at the element's
    angle limit, within one period's braking of it, never past it nor above its rate."""
    limit, (_, (rate, accel), _), angle = limiter_and_limits()
    q, v, peak = 0.0, 0.0, 0.0
    for _ in range(1000):
        a = float(np.asarray(limit(states(theta=q, theta_rate=v), [0.0, 100 * accel * push, 0.0])).ravel()[1])
        assert abs(a) <= accel and abs(v + a * T) <= rate * (1 + 1e-15)
        q, v = q + v * T + a * T * T / 2, v + a * T
        peak = max(peak, abs(q))
    assert peak <= angle
    assert abs(q) > angle - accel * T * T and abs(v) < accel * T
