"""A whole sampled-data closed loop compiled into one CasADi Function.

Same sequence as :class:`~offshore_ocp.control.closed_loop.ClosedLoopSimulator` (measure
at t_k, the controller sees the measurement ``delay`` periods old, or the first one while
its buffer fills, its output is held over the period while RK4 integrates the plant), but
the controller is itself symbolic, so plant step + controller step is one SX Function
``mapaccum``-ed over the run and ``map``-ped over cases (threads): a run costs one call.
Use it when many runs are needed (sweeps, surrogate training data); use the Python-callable
simulator for controllers that cannot be written symbolically (an MPC's solver).

A controller is an object with ``n_state`` (its memory), ``initial_state()``, and
``step(t, measurement, state) -> (u, next state, log)`` written with CasADi operations
(``log`` a column of what to record, e.g. the reference it used).
"""
import casadi as ca
import numpy as np

from .period_step import period_step_function


def loop_function(model, controller, period, substeps, measured, n_periods, delay_periods=0):
    """Function (x0, p) -> (Y, U, LOG, x_end, X): outputs ``Y`` (model outputs at the
    sample instants t_k, k = 0..n-1, with u_k), commands ``U``, the controller log ``LOG``
    and the states ``X`` at t_k."""
    step_plant = period_step_function(model, period, substeps)
    exprs = [model.x[n] if n in model.x else model.y[n] for n in measured]
    measure = model.function("measure", ca.vertcat(*exprs))
    nm, d = len(measured), int(delay_periods)
    nc = int(controller.n_state)

    t = ca.SX.sym("t")
    x = ca.SX.sym("x", model.nx)
    u_prev = ca.SX.sym("u_prev", model.nu)
    c = ca.SX.sym("c", nc)
    buf = ca.SX.sym("buf", nm * d)
    p = ca.SX.sym("p", len(model.p))
    m_now = measure(t, x, u_prev, p)
    if d:
        seen = buf[:nm]
        buf_next = ca.vertcat(buf[nm:], m_now)
    else:
        seen, buf_next = m_now, buf
    u, c_next, log = controller.step(t, dict(zip(measured, ca.vertsplit(seen))), c)
    u = ca.vertcat(u)
    xf, _ = step_plant(t, x, u, p)
    y = model.outputs(t, x, u, p)
    acc = ca.vertcat(t, x, u_prev, c, buf)
    acc_next = ca.vertcat(t + period, xf, u, c_next, buf_next)
    one = ca.Function("loop_step", [acc, p], [acc_next, ca.vertcat(y, u, log, x)])
    run = one.mapaccum("loop", int(n_periods))

    x0 = ca.MX.sym("x0", model.nx)
    P = ca.MX.sym("p", len(model.p))
    u0 = ca.DM.zeros(model.nu)
    m0 = measure(0.0, x0, u0, P)
    acc0 = ca.vertcat(0.0, x0, u0, ca.DM(controller.initial_state()), ca.repmat(m0, d, 1))
    A, out = run(acc0, ca.repmat(P, 1, int(n_periods)))
    ny, nu = len(model.output_names), model.nu
    nl = out.shape[0] - ny - nu - model.nx
    return ca.Function("closed_loop", [x0, P],
                       [out[:ny, :], out[ny:ny + nu, :], out[ny + nu:ny + nu + nl, :],
                        A[1:1 + model.nx, -1], out[ny + nu + nl:, :]],
                       ["x0", "p"], ["y", "u", "log", "x_end", "x"])


def run_cases(function, x0, params, threads=2):
    """Evaluate a :func:`loop_function` for every parameter column of ``params`` (np x n)
    in parallel threads; returns (Y, U, LOG, X) each (cases, rows, periods)."""
    params = np.atleast_2d(np.asarray(params, float))
    n = params.shape[1]
    F = function.map(n, "thread", max(1, min(int(threads), n)))
    Y, U, L, _, X = F(ca.repmat(ca.DM(x0), 1, n), params)
    periods = X.shape[1] // n
    return tuple(np.asarray(M).reshape(M.shape[0], n, periods).transpose(1, 0, 2) for M in (Y, U, L, X))
