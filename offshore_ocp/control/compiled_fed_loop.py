"""A closed loop fed its motion per period, compiled into one CasADi Function.

The compiled twin of :func:`~offshore_ocp.control.fed_loop.run_fed_loop`: the plant's last
parameters are per-period inputs (the pulley's or the vessel's motion as Hermite data) and
its time is local to the period; the controller is symbolic (``n_state``,
``initial_state()``, ``step(t, measurement, state) -> (u, next state, log)``, as in
:mod:`~offshore_ocp.control.sampled_loop`). Per period k, at t_k = k T:

    1. the measurement is the named states/outputs at t_k (with u_{k-1}) and the sensor
       channels of period k (what a motion reference unit read then);
    2. the controller sees the measurement of period k - delay (the first one while the
       buffer fills) and returns u_k;
    3. RK4 integrates the plant over ``substeps`` steps with u_k held and
       p = [fixed; inputs[:, k]].

Plant step + controller step is one SX Function ``mapaccum``-ed over the run, so a run is
one call and a batch of runs is one ``map``: the cheap controllers of an operability
study cost compiled code only.
"""
import casadi as ca
import numpy as np

from .command_laws import Idle as SymbolicIdle  # noqa: F401  (the drives at rest, a law of these loops)
from .period_step import period_step_function


def fed_loop_function(model, controller, period, substeps, measured, n_periods, n_inputs,
                      sensor_names=(), delay_periods=0):
    """Function (x0, p, inputs, sensors) -> (y, u, log, x_end, x): ``p`` the plant's fixed
    parameters, ``inputs`` (n_inputs x n) its per-period motion, ``sensors``
    (len(sensor_names) x n) the channels the controller reads; outputs ``y`` and states
    ``x`` at t_k (with u_k), commands ``u`` and the controller's ``log`` per period."""
    step_plant = period_step_function(model, period, substeps)
    exprs = [model.x[n] if n in model.x else model.y[n] for n in measured]
    measure = model.function("measure", ca.vertcat(*exprs))
    names = tuple(measured) + tuple(sensor_names)
    nm, ns, d = len(names), len(sensor_names), int(delay_periods)
    nf = len(model.p) - int(n_inputs)

    k_time = ca.SX.sym("t")
    x = ca.SX.sym("x", model.nx)
    u_prev = ca.SX.sym("u_prev", model.nu)
    c = ca.SX.sym("c", int(controller.n_state))
    buf = ca.SX.sym("buf", nm * d)
    fixed = ca.SX.sym("fixed", nf)
    column = ca.SX.sym("column", int(n_inputs) + ns)
    p = ca.vertcat(fixed, column[:int(n_inputs)])
    m_now = ca.vertcat(measure(0.0, x, u_prev, p), column[int(n_inputs):])
    if d:
        seen, buf_next = buf[:nm], ca.vertcat(buf[nm:], m_now)
    else:
        seen, buf_next = m_now, buf
    u, c_next, log = controller.step(k_time, dict(zip(names, ca.vertsplit(seen))), c)
    u = ca.vertcat(u)
    xf, _ = step_plant(0.0, x, u, p)
    y = model.outputs(0.0, x, u, p)
    acc = ca.vertcat(k_time, x, u_prev, c, buf)
    # the first measurement fills the delay buffer (the controller sees m_0 until m_d)
    first = ca.Function("first", [x, u_prev, fixed, column], [ca.repmat(m_now, d, 1)]) if d else None
    one = ca.Function("loop_step", [acc, fixed, column],
                      [ca.vertcat(k_time + period, xf, u, c_next, buf_next), ca.vertcat(y, u, log, x)])
    n = int(n_periods)
    run = one.mapaccum("loop", n)

    x0 = ca.MX.sym("x0", model.nx)
    P = ca.MX.sym("p", nf)
    inputs = ca.MX.sym("inputs", int(n_inputs), n)
    sensors = ca.MX.sym("sensors", ns, n)
    columns = ca.vertcat(inputs, sensors)
    buf0 = first(x0, ca.DM.zeros(model.nu), P, columns[:, 0]) if d else ca.MX(0, 1)
    acc0 = ca.vertcat(0.0, x0, ca.DM.zeros(model.nu), ca.DM(controller.initial_state()), buf0)
    A, out = run(acc0, ca.repmat(P, 1, n), columns)
    ny, nu, nl = len(model.output_names), model.nu, out.shape[0] - len(model.output_names) - model.nu - model.nx
    return ca.Function("fed_closed_loop", [x0, P, inputs, sensors],
                       [out[:ny, :], out[ny:ny + nu, :], out[ny + nu:ny + nu + nl, :],
                        A[1:1 + model.nx, -1], out[ny + nu + nl:, :]],
                       ["x0", "p", "inputs", "sensors"], ["y", "u", "log", "x_end", "x"])


def run_fed_cases(function, x0, fixed, inputs, sensors, threads=1):
    """Evaluate a :func:`fed_loop_function` for a batch: ``x0`` (nx x cases or nx),
    ``fixed`` (nf), ``inputs`` and ``sensors`` lists of per-case matrices; returns
    (Y, U, LOG, X) each (cases, rows, periods)."""
    n = len(inputs)
    X0 = np.asarray(x0, float)
    X0 = np.repeat(X0.reshape(-1, 1), n, axis=1) if X0.ndim == 1 else X0
    F = function.map(n, "thread", max(1, min(int(threads), n))) if n > 1 else function
    P = np.repeat(np.asarray(fixed, float).reshape(-1, 1), n, axis=1)
    Y, U, L, _, X = F(X0, P, np.hstack(inputs), np.hstack(sensors))
    periods = X.shape[1] // n
    return tuple(np.asarray(M).reshape(M.shape[0], n, periods).transpose(1, 0, 2) for M in (Y, U, L, X))
