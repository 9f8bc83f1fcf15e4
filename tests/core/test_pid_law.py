"""One PID period in CasADi operations (``control/pid_law.py``) against the analytic closed
loop of a first-order plant and the anti-windup's fixed points."""
import math

import casadi as ca
import numpy as np
import pytest

from offshore_ocp.control.pid import PID, first_order_loop_reference
from offshore_ocp.control.pid_law import pid_step

T = 0.1


def pid_function(pid, setpoint, u_min=None, u_max=None):
    """(y, started, memory) -> (u, next memory) of one period."""
    y, started, memory = ca.SX.sym("y"), ca.SX.sym("started"), ca.SX.sym("m", 3)
    u, nxt, _ = pid_step(pid, tuple(memory[i] for i in range(3)), started, setpoint, y, u_min, u_max)
    return ca.Function("pid", [y, started, memory], [u, ca.vertcat(*nxt)])


def test_a_p_law_closes_the_analytic_first_order_loop():
    """u_k = kp (r - y_k) on the exactly discretised first-order plant: y_k of the closed form."""
    K, tau, kp, n = 2.0, 1.5, 0.8, 60
    step = pid_function(PID(kp, dt=T), 1.0)
    a = math.exp(-T / tau)
    y, memory, ys = 0.0, np.zeros(3), []
    for k in range(n):
        ys.append(y)
        u, memory = step(y, float(k > 0), memory)
        y = a * y + K * (1 - a) * float(u)
    np.testing.assert_allclose(ys, first_order_loop_reference(K, tau, kp, T, n), rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize("anti_windup", ["back-calculation", "conditional"])
def test_the_integral_stops_winding_up_at_the_saturated_output(anti_windup):
    """A constant error the saturated output cannot remove: back-calculation settles the
    integral where ki e + (u - v) / Tt = 0; conditional integration freezes it from the first
    saturated period on, one step past the saturation."""
    kp, ki, hi, e = 0.1, 2.0, 0.35, 1.0
    pid = PID(kp, ki, dt=T, anti_windup=anti_windup)
    step = pid_function(pid, e, -hi, hi)
    memory, outputs, integrals = np.zeros(3), [], []
    for k in range(400):
        u, memory = step(0.0, float(k > 0), memory)
        outputs.append(float(u))
        integrals.append(float(memory[0]))
    assert outputs[-1] == hi and max(outputs) == hi
    if anti_windup == "back-calculation":       # v = hi + Tt ki e, Tt = kp / ki
        assert integrals[-1] + kp * e == pytest.approx(hi + pid.tt * ki * e, rel=1e-12)
    else:
        first = outputs.index(hi)               # the first saturated period: integration stops
        assert first > 0 and outputs[first - 1] < hi
        assert len(set(integrals[first - 1:])) == 1
        assert integrals[-1] == pytest.approx(ki * T * e * first, rel=1e-12)
