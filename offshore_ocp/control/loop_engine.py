"""The closed-loop engine: one period of a sampled-data loop as one CasADi Function, run
stepped from Python, compiled over a whole run (``mapaccum``) or mapped over a batch of
runs (``map``). The three give the same numbers because they evaluate the same graph.

The plant is a Model whose last ``n_inputs`` parameters are per-period inputs (the pulley's
or the vessel's motion as Hermite data, ``motion/pulley_input.py``, ``motion/dof_input.py``)
with its time local to the period, or, with ``n_inputs = 0``, a Model in global time. The
controller is a *law*: an object with

- ``n_state`` (its memory) and ``initial_state()``;
- ``n_inputs`` (optional, default 0): rows of exogenous input per period that the law reads
  undelayed (a motion prediction made from what the MRU had measured by then);
- ``step(t, m, state[, inputs]) -> (u, next state, log)`` in CasADi operations;
- ``symbol`` (optional, default ``ca.SX``): ``ca.MX`` for laws that call Functions which
  cannot be expanded (a QP solver).

Per period k, at t_k = t0 + k T:

    1. the measurement is the named states/outputs at t_k (with u_{k-1}) and the sensor
       channels of period k (what a motion reference unit read then);
    2. the law sees the measurement of period k - delay (the first one while the buffer
       fills) and its own inputs of period k, and returns u_k;
    3. RK4 integrates the plant over ``substeps`` steps with u_k held and
       p = [fixed; plant inputs of period k].
"""
from dataclasses import dataclass

import casadi as ca
import numpy as np

from .period_step import period_step_function


def law_inputs(law):
    return int(getattr(law, "n_inputs", 0))


@dataclass
class LoopEngine:
    """The period Function ``step`` (acc, fixed, column) -> (next acc, out) and its layout.

    acc = [t, x, u_prev, law memory, delay buffer]; column = [plant inputs, sensors, law
    inputs] of one period; out = [y, u, log, x] at t_k (y with u_k), and with ``fine`` the
    states at the period's RK4 steps (nx x substeps, by columns)."""

    step: ca.Function
    first: ca.Function | None      # the delay buffer's first contents, from period 0
    seen: ca.Function              # (acc, fixed, column) -> the measurement the law sees
    names: tuple                   # of the measurement's rows
    nx: int
    nu: int
    ny: int
    n_log: int
    substeps: int
    fine: bool
    n_state: int
    n_buffer: int
    n_fixed: int
    n_column: int
    period: float
    n_plant_inputs: int = 0        # > 0: the plant's time is local to the period

    def initial_acc(self, x0, c0, fixed, column0):
        buf = np.asarray(self.first(x0, np.zeros(self.nu), fixed, column0)).ravel() if self.first else []
        return np.r_[0.0, np.ravel(x0), np.zeros(self.nu), np.ravel(c0), buf]

    def run_function(self, n_periods):
        """Function (acc0, fixed, columns) -> (acc_end, outs): the run compiled by mapaccum."""
        acc = ca.MX.sym("acc0", self.step.size1_in(0))
        fixed = ca.MX.sym("fixed", self.n_fixed)
        n = int(n_periods)
        cols = ca.MX.sym("columns", self.n_column, n)
        if self.n_column:
            A, out = self.step.mapaccum("loop", n)(acc, ca.repmat(fixed, 1, n), cols)
        else:       # CasADi's mapaccum over an empty input builds far slower: the step without it
            sym = ca.SX if self.step.is_a("SXFunction") else ca.MX
            a, f = (sym.sym(s, self.step.sparsity_in(i)) for i, s in enumerate(("acc", "fixed")))
            step = ca.Function("loop_step", [a, f], self.step(a, f, ca.DM(0, 1)))
            A, out = step.mapaccum("loop", n)(acc, ca.repmat(fixed, 1, n))
        return ca.Function("closed_loop", [acc, fixed, cols], [A[:, -1], out], ["acc0", "fixed", "columns"],
                           ["acc_end", "out"])

    def split(self, out):
        """(Y, U, LOG, X) rows of an ``out`` matrix (rows x periods)."""
        out = np.asarray(out)
        ends = np.cumsum([self.ny, self.nu, self.n_log, self.nx])
        return out[:ends[0]], out[ends[0]:ends[1]], out[ends[1]:ends[2]], out[ends[2]:ends[3]]

    def x_end(self, acc):
        return np.asarray(acc).ravel()[1:1 + self.nx]

    def fine_states(self, out, x_end):
        """The states on the fine grid (nx x periods * substeps + 1) of a ``fine`` run."""
        n, S = out.shape[1], self.substeps
        xs = np.asarray(out)[-self.nx * S:].reshape(self.nx, S, n, order="F")
        return np.column_stack([xs.transpose(0, 2, 1).reshape(self.nx, n * S), np.ravel(x_end)])

    def fine_outputs(self, model, out, acc_end, fixed, plant_inputs):
        """(t, X, U per period (n x nu), outputs by name) on the fine grid of a ``fine`` run
        of ``model``, its outputs evaluated at every RK4 step with the period's command
        (the last point with the last one); ``plant_inputs`` (n_plant_inputs x n)."""
        _, U, _, _ = self.split(out)
        n, S, T = U.shape[1], self.substeps, self.period
        X = self.fine_states(out, self.x_end(acc_end))
        t = np.arange(n * S + 1) * (T / S)
        tau = np.r_[np.tile(np.arange(S) * (T / S), n), T] if self.n_plant_inputs else t
        fixed = np.asarray(fixed, float).reshape(-1, 1)
        P = np.repeat(np.vstack([np.repeat(fixed, n, axis=1), np.asarray(plant_inputs).reshape(-1, n)]), S, axis=1)
        P = np.hstack([P, P[:, -1:]])
        Uf = np.hstack([np.repeat(U, S, axis=1), U[:, -1:]])
        Y = np.asarray(model.outputs.map(t.size)(tau.reshape(1, -1), X, Uf, P))
        return t, X, U.T, {name: Y[i] for i, name in enumerate(model.output_names)}


def loop_engine(model, law, period, substeps, measured, n_inputs, sensor_names=(), delay_periods=0, fine=False):
    """The :class:`LoopEngine` of ``law`` on ``model`` (module docstring); ``fine``: also
    give the states at every RK4 step."""
    sym = getattr(law, "symbol", ca.SX)
    step_plant = period_step_function(model, period, substeps)
    exprs = [model.x[n] if n in model.x else model.y[n] for n in measured]
    measure = model.function("measure", ca.vertcat(*exprs))
    names = tuple(measured) + tuple(sensor_names)
    nm, ns, d, ni = len(names), len(sensor_names), int(delay_periods), int(n_inputs)
    nf, nl = len(model.p) - ni, law_inputs(law)
    local = ni > 0                                  # a fed plant's time is local to the period

    t = sym.sym("t")
    x = sym.sym("x", model.nx)
    u_prev = sym.sym("u_prev", model.nu)
    c = sym.sym("c", int(law.n_state))
    buf = sym.sym("buf", nm * d)
    fixed = sym.sym("fixed", nf)
    column = sym.sym("column", ni + ns + nl)
    p = ca.vertcat(fixed, column[:ni])
    tm = 0.0 if local else t
    m_now = ca.vertcat(measure(tm, x, u_prev, p), column[ni:ni + ns])
    seen, buf_next = (buf[:nm], ca.vertcat(buf[nm:], m_now)) if d else (m_now, buf)
    m = dict(zip(names, ca.vertsplit(seen)))
    u, c_next, log = law.step(t, m, c, column[ni + ns:]) if nl else law.step(t, m, c)
    u = ca.vertcat(u)
    xf, xs = step_plant(tm, x, u, p)
    y = model.outputs(tm, x, u, p)
    log = ca.vertcat(log)
    acc = ca.vertcat(t, x, u_prev, c, buf)
    out = ca.vertcat(y, u, log, x, ca.vec(xs)) if fine else ca.vertcat(y, u, log, x)
    step = ca.Function("loop_step", [acc, fixed, column], [ca.vertcat(t + period, xf, u, c_next, buf_next), out])
    # the buffer's first contents: the measurement at t = 0 (the run's start, initial_acc)
    m_first = m_now if local else ca.substitute(m_now, t, sym(0.0))
    first = ca.Function("first", [x, u_prev, fixed, column], [ca.repmat(m_first, d, 1)]) if d else None
    shown = ca.Function("seen", [acc, fixed, column], [seen])
    return LoopEngine(step, first, shown, names, model.nx, model.nu, len(model.output_names), log.numel(),
                      int(substeps), fine, int(law.n_state), nm * d, nf, ni + ns + nl, float(period), ni)


def run_stepped(engine, acc0, fixed, columns):
    """The run period by period from Python (the same ``step`` Function): (acc_end, out)."""
    acc, outs = ca.DM(acc0), []
    fixed = ca.DM(fixed)
    for k in range(columns.shape[1]):
        acc, out = engine.step(acc, fixed, columns[:, k])
        outs.append(np.asarray(out).ravel())
    return np.asarray(acc).ravel(), np.column_stack(outs)


def run_compiled(engine, acc0, fixed, columns, threads=1, function=None):
    """A batch of runs through one ``mapaccum`` Function mapped over cases: ``acc0`` (rows x
    cases), ``fixed`` the plant's fixed parameters (one column for every case, or one
    column per case), ``columns`` a list of per-case (n_column x n) matrices; returns the
    per-case (acc_end, out) of each. ``function``: the engine's
    :meth:`~LoopEngine.run_function` for n periods, when it is kept."""
    n_cases, n = len(columns), columns[0].shape[1]
    F = engine.run_function(n) if function is None else function
    if n_cases > 1:
        F = F.map(n_cases, "thread", max(1, min(int(threads), n_cases)))
    P = np.asarray(fixed, float)
    P = P if P.ndim == 2 else np.repeat(P.reshape(-1, 1), n_cases, axis=1)
    acc, out = F(np.asarray(acc0, float).reshape(-1, n_cases), P, np.hstack(columns))
    acc, out = np.asarray(acc), np.asarray(out)
    return [(acc[:, i], out[:, i * n:(i + 1) * n]) for i in range(n_cases)]
