"""The loop engine on a plant in global time (no per-period inputs): a delayed law, the
sea case in per-case parameters, compiled = stepped = an independent numpy loop."""
import casadi as ca
import numpy as np
import pytest

from offshore_ocp.control.loop_engine import loop_engine, run_compiled, run_stepped
from offshore_ocp.models.model import Model

TAU, GAIN, PERIOD, SUBSTEPS, DELAY, N = 0.7, 3.0, 0.1, 4, 3, 60


class Proportional:
    """u = k (r - y) with a memory that counts the periods (logged), for the loop test."""

    n_state = 1

    def initial_state(self):
        return [0.0]

    def step(self, t, m, state):
        return GAIN * (1.0 - m["y"]), state + 1.0, ca.vertcat(state, t)


def forced_first_order():
    """tau y' = -y + u + a sin(t): the forcing's amplitude ``a`` is the case's parameter."""
    t, y, u, a = ca.SX.sym("t"), ca.SX.sym("y"), ca.SX.sym("u"), ca.SX.sym("a")
    return Model("forced_first_order", t, y, u, a, (-y + u + a * ca.sin(t)) / TAU, ["y"], ["u"], ["a"], [0.0],
                 x0=[0.2])


def numpy_loop(a, y0=0.2):
    """The same sampled loop written out: the law sees y of period max(k - delay, 0), RK4
    holds u over the period."""
    f = lambda t, y, u: (-y + u + a * np.sin(t)) / TAU
    h, y, seen, U, Y = PERIOD / SUBSTEPS, y0, [], [], []
    for k in range(N):
        seen.append(y)
        u = GAIN * (1.0 - seen[max(k - DELAY, 0)])
        U.append(u)
        Y.append(y)
        t = k * PERIOD
        for _ in range(SUBSTEPS):
            k1 = f(t, y, u)
            k2 = f(t + h / 2, y + h / 2 * k1, u)
            k3 = f(t + h / 2, y + h / 2 * k2, u)
            k4 = f(t + h, y + h * k3, u)
            y, t = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4), t + h
    return np.array(U), np.array(Y)


@pytest.fixture(scope="module")
def engine():
    return loop_engine(forced_first_order(), Proportional(), PERIOD, SUBSTEPS, ("y",), 0, delay_periods=DELAY)


def _acc0(engine, a):
    return engine.initial_acc([0.2], [0.0], [a], np.zeros(0))


def test_compiled_equals_stepped_and_a_numpy_loop(engine):
    amplitudes = [0.0, 0.8]
    columns = [np.zeros((0, N))] * 2
    acc0 = np.column_stack([_acc0(engine, a) for a in amplitudes])
    compiled = run_compiled(engine, acc0, np.array([amplitudes]), columns, threads=2)
    for a, (acc_c, out_c) in zip(amplitudes, compiled):
        acc_s, out_s = run_stepped(engine, _acc0(engine, a), [a], columns[0])
        assert np.array_equal(out_c, out_s) and np.array_equal(acc_c, acc_s)
        _, U, LOG, X = engine.split(out_c)
        U_ref, Y_ref = numpy_loop(a)
        assert np.allclose(U[0], U_ref, rtol=0, atol=1e-12)
        assert np.allclose(X[0], Y_ref, rtol=0, atol=1e-12)
        assert np.array_equal(LOG[0], np.arange(N)) and np.allclose(LOG[1], np.arange(N) * PERIOD)
    # the forcing reached the plant through each case's own parameter
    assert np.abs(engine.split(compiled[1][1])[3] - engine.split(compiled[0][1])[3]).max() > 0.05


def test_delay_buffer_starts_with_the_first_measurement(engine):
    _, out = run_stepped(engine, _acc0(engine, 0.0), [0.0], np.zeros((0, N)))
    U = engine.split(out)[1][0]
    # the law sees y(0) = 0.2 for periods 0..delay: the same command until the buffer fills
    assert np.all(U[:DELAY + 1] == GAIN * (1.0 - 0.2)) and U[DELAY + 1] != U[DELAY]


def test_one_fixed_column_serves_every_case(engine):
    columns = [np.zeros((0, N))] * 2
    acc0 = np.column_stack([_acc0(engine, 0.5)] * 2)
    shared = run_compiled(engine, acc0, [0.5], columns, threads=2)
    per_case = run_compiled(engine, acc0, np.array([[0.5, 0.5]]), columns, threads=2)
    assert all(np.array_equal(a[1], b[1]) for a, b in zip(shared, per_case))
