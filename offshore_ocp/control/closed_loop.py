"""Generic closed-loop simulation of a :class:`~offshore_ocp.models.Model` under a sampled controller.

The plant is integrated by classical RK4 at a fine step ``period / substeps``. One
controller period is a single CasADi SX Function built once,

    period_step(t_k, x_k, u_k, p) -> (x_{k+1}, xs)      xs: the states at the fine steps,

so the loop in Python only calls compiled code once per period. The controller is a
:class:`~offshore_ocp.control.controller.Controller`, ``controller(k, measured) -> u_k``
(``measured`` a dict of the measured names, states or outputs of the model); its output
is held constant over the period (zero-order hold). Sequence at each sample t_k = t0 + k T:

    1. measure m_k = h(t_k, x_k) (outputs that depend on u see u_{k-1});
    2. the controller sees m_{k-d} (a measurement delay of d periods; before t0 + d T it
       sees m_0) and returns u_k;
    3. integrate x over <t_k, t_k + T> with u_k held.

Outputs of the model are evaluated once at the end on the whole fine grid (``map``).
"""
import time
from collections import deque
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from .period_step import period_step_function


@dataclass
class ClosedLoopResult:
    """Trajectories on the fine grid ``t`` (``x``, ``u`` held, ``y`` outputs, by name),
    the controller's samples (``t_control``, ``u_control``, the ``measurements`` it saw)
    and ``stats`` (wall time, periods, substeps)."""

    t: np.ndarray
    x: dict
    u: dict
    y: dict
    t_control: np.ndarray
    u_control: np.ndarray
    measurements: dict
    stats: dict = field(default_factory=dict)

    def window(self, t_end):
        """Index mask of the fine grid over <t0, t_end>."""
        return self.t <= t_end + 1e-9


class ClosedLoopSimulator:
    """Sampled-data closed loop around a Model.

    Parameters
    ----------
    model : the plant (its ``rhs``, ``outputs``, ``x0`` and ``param_values``).
    period : controller period T, s (zero-order hold of the controller's output).
    substeps : RK4 steps per period (fine step T / substeps).
    measured : names (states or outputs of the model) the controller receives.
    delay : measurement delay, s; a whole number of periods.
    params : plant parameter values (default ``model.param_values``).
    """

    def __init__(self, model, period, substeps=4, measured=None, delay=0.0, params=None, jit=False):
        self.model = model
        self.period = float(period)
        if not self.period > 0:
            raise ValueError("period must be positive")
        self.substeps = int(substeps)
        self.period_step = period_step_function(model, self.period, self.substeps, jit=jit)
        self.params = np.asarray(model.param_values if params is None else params, dtype=float)
        measured = tuple(measured) if measured is not None else tuple(model.output_names)
        exprs = []
        for name in measured:
            if name in model.x:
                exprs.append(model.x[name])
            elif name in model.y:
                exprs.append(model.y[name])
            else:
                raise KeyError(f"{name!r} is neither a state nor an output of {model.name}")
        self.measured = measured
        self.measure = model.function("measure", ca.vertcat(*exprs))
        n = delay / self.period
        if delay < 0 or abs(n - round(n)) > 1e-9 * max(1.0, n):
            raise ValueError(f"delay {delay} s is not a whole number of periods of {self.period} s")
        self.delay_periods = int(round(n))

    def run(self, controller, t_end, x0=None, t0=0.0, u0=None):
        """Simulate ``controller`` (a :class:`~offshore_ocp.control.controller.Controller`)
        over <t0, t_end> (t_end - t0 a whole number of periods, rounded); ``u0`` is the
        input the first measurement sees (default zeros)."""
        m, T = self.model, self.period
        n = int(round((t_end - t0) / T))
        if n < 1:
            raise ValueError("the simulation needs at least one controller period")
        x = np.asarray(m.x0 if x0 is None else x0, dtype=float).reshape(-1).copy()
        if x.size != m.nx:
            raise ValueError(f"x0 has {x.size} values, the model {m.nx} states")
        u_prev = np.zeros(m.nu) if u0 is None else np.asarray(u0, dtype=float).reshape(-1)
        p = self.params
        S = self.substeps
        X = np.empty((m.nx, n * S + 1))
        U = np.empty((m.nu, n * S + 1))
        Uc = np.empty((n, m.nu))
        Mseen = np.empty((n, len(self.measured)))
        buffer = deque(maxlen=self.delay_periods + 1)
        start = time.perf_counter()
        ctrl_time = 0.0
        for k in range(n):
            tk = t0 + k * T
            meas = np.asarray(self.measure(tk, x, u_prev, p)).ravel()
            buffer.append(meas)
            seen = buffer[0]          # m_{k-d}, or m_0 while the buffer fills
            Mseen[k] = seen
            c0 = time.perf_counter()
            u = np.asarray(controller(k, dict(zip(self.measured, seen.tolist()))), dtype=float).reshape(-1)
            ctrl_time += time.perf_counter() - c0
            if u.size != m.nu:
                raise ValueError(f"the controller returned {u.size} inputs, the model takes {m.nu}")
            xf, xs = self.period_step(tk, x, u, p)
            X[:, k * S:(k + 1) * S] = np.asarray(xs)
            U[:, k * S:(k + 1) * S] = u[:, None]
            Uc[k] = u
            x = np.asarray(xf).ravel()
            if not np.all(np.isfinite(x)):
                raise FloatingPointError(f"closed loop diverged at t = {tk + T:.6g} s")
            u_prev = u
        X[:, -1] = x
        U[:, -1] = u_prev
        loop_time = time.perf_counter() - start
        t = t0 + np.arange(n * S + 1) * (T / S)
        N = t.size
        Y = np.asarray(m.outputs.map(N)(t.reshape(1, -1), X, U, np.repeat(p.reshape(-1, 1), N, axis=1)))
        return ClosedLoopResult(
            t=t,
            x={name: X[i] for i, name in enumerate(m.x.names)},
            u={name: U[i] for i, name in enumerate(m.u.names)},
            y={name: Y[i] for i, name in enumerate(m.output_names)},
            t_control=t0 + np.arange(n) * T,
            u_control=Uc,
            measurements={name: Mseen[:, i] for i, name in enumerate(self.measured)},
            stats={"wall_time_s": loop_time, "controller_time_s": ctrl_time, "periods": n,
                   "substeps": S, "fine_step_s": T / S, "period_s": T,
                   "delay_periods": self.delay_periods},
        )


def simulate_closed_loop(model, controller, t_end, period, substeps=4, x0=None, measured=None,
                         delay=0.0, params=None, t0=0.0):
    """One-shot :class:`ClosedLoopSimulator` run (builds the period step each call)."""
    sim = ClosedLoopSimulator(model, period, substeps, measured=measured, delay=delay, params=params)
    return sim.run(controller, t_end, x0=x0, t0=t0)
