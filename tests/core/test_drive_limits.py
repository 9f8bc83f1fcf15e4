"""The drives' limiter, written once in CasADi operations: analytic values on numbers, the
same floats in a Function's graph, and the braking that keeps a position limit."""
import casadi as ca
import numpy as np
import pytest

from offshore_ocp.control.drive_limits import braking_speed, clamp_acceleration, clamped_acceleration

T, V, A = 0.1, 2.5, 2.0


def test_the_speed_window_then_the_acceleration_limit():
    assert clamped_acceleration(5.0, 0.0, T, V, A) == 2.0
    assert clamped_acceleration(2.0, 2.45, T, V, A) == pytest.approx(0.5)        # the speed limit next period
    assert clamped_acceleration(-3.0, -2.45, T, V, A) == pytest.approx(-0.5)
    assert clamped_acceleration(0.3, 1.0, T, V, A) == 0.3
    assert clamped_acceleration(2.0, 3.0, T, V, A) == -2.0                      # too fast: brake at the limit


def test_braking_speed_stops_at_the_limit():
    """From the braking speed v1, braking at A in whole periods ends within the limit."""
    x, v, x_max = 0.5, 0.8, 1.0
    v1 = float(braking_speed(x, v, T, x_max, A))
    assert v1 > 0
    pos, speed = x + (v + v1) * T / 2, v1
    while speed > 0:
        a = -min(A, speed / T)
        pos, speed = pos + speed * T + a * T * T / 2, speed + a * T
    assert x_max - v1 * T < pos <= x_max + 1e-12      # within the limit, by about the margin v1 T / 2
    assert float(braking_speed(1.2, 0.0, T, x_max, A)) == pytest.approx(-0.2 / T)   # past it: back in one period


def test_the_function_gives_the_numbers_floats():
    """Evaluated in an SX Function (as in a law or a generated step) and on numbers, the
    same operations give the same floats."""
    a, s, x = ca.SX.sym("a"), ca.SX.sym("s"), ca.SX.sym("x")
    F = ca.Function("limit", [a, s, x], [clamp_acceleration(a, s, T, V, A, x, 1.0)])
    rng = np.random.default_rng(3)
    for a_, s_, x_ in rng.uniform([-4, -3, -1.3], [4, 3, 1.3], (400, 3)):
        assert float(F(a_, s_, x_)) == clamped_acceleration(a_, s_, T, V, A, x_, 1.0)
