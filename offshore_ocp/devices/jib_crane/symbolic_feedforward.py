"""The jib crane's feedforward + PID (:class:`~offshore_ocp.devices.jib_crane.feedforward.IkFeedforwardPid`)
written with CasADi operations, so that it compiles with the plant into one loop Function
(:mod:`~offshore_ocp.control.compiled_fed_loop`) and an operability study's PID cases cost
compiled code only.

The same law, step for step (see there): the measured DOFs extrapolated over the delay;
a fixed number of Newton iterations of the quasi-static IK from the last solution (kept
when the iterate is not finite) and the IK's rates; the PIDs of the three loop axes (the
``PID`` objects' own gains, derivative filter and anti-windup) on the load's position,
its z through the critically damped low-pass; the drives' states carried over the delay
by the accelerations the controller has itself applied; the servo law and the drives'
limiter, the element braked before its angle limit. The numeric steps (the 3 x 3 solve,
the products) round as numpy rounds them (``symbolic_blocks.py``).

The controller reads the measured DOF record as sensor channels (``SENSORS``: the MRU's
values and rates of the six DOFs at the period's sample), delayed with the measurement,
so it sees the record row the Python controller reads.

State: [IK solution (3), per axis (z, radial, tangential) the PID's integral, derivative
and previous measurement (9), the z low-pass's two stages (2), started (1), the last
``delay`` applied accelerations, oldest first (3 per period)]. Log: whether the IK's
Newton iterate was not finite this period (the Python controller's ``newton_failures``).
"""
import casadi as ca
import numpy as np

from ...control.pid import PID
from ...motion.dof_input import DOFS
from .feedforward import AXES, DRIVE_STATES
from .gains import drive_sensitivities
from .ik import ik_functions
from .loop import LowPass2
from .symbolic_blocks import low_pass_expr, lu_solve_expr, pid_update_expr, product

SENSORS = tuple(f"measured_{d}" for d in DOFS) + tuple(f"measured_{d}_rate" for d in DOFS)


def _finite(v):
    ok = ca.SX(1)
    for i in range(v.numel()):
        ok = ca.logic_and(ok, ca.fabs(v[i]) < ca.inf)       # false for NaN too
    return ok


class SymbolicIkFeedforwardPid:
    """``step(t, m, state) -> ((drum, theta, gamma) accelerations, next state, log)``;
    ``m`` holds the plant's states and the ``SENSORS`` channels of the period the
    controller sees. The arguments are those of :class:`IkFeedforwardPid` less the
    record; ``limiter(x, u)`` takes the states by name (``SymbolicLimiter``)."""

    name = "pid"
    log_names = ("newton_failure",)

    def __init__(self, params, dof_input, period, delay_periods, limiter, gains, z_filter=None,
                 servo_bandwidth=4.0, newton_iterations=3):
        self.residual, self.rate, r_L0 = ik_functions(params, dof_input)
        self.period, self.delay = float(period), int(delay_periods)
        self.limiter = limiter
        self.ws, self.newton_iterations = float(servo_bandwidth), int(newton_iterations)
        sens = drive_sensitivities(params, dof_input)
        axis_vectors = {"z": np.array([0.0, 0.0, 1.0]), "radial": sens["radial"],
                        "tangential": sens["tangential"]}
        self.axis_vectors = [axis_vectors[a] for a in AXES]
        self.setpoints = [float(e @ r_L0) for e in self.axis_vectors]
        self.sensitivity = [sens["drum_angle"], sens["theta"], sens["gamma"]]
        self.pids = [PID(gains[a].kp, gains[a].ki, gains[a].kd, period,
                         derivative_filter=gains[a].derivative_filter) for a in AXES]
        self.z_pole = None if z_filter is None else LowPass2(z_filter, period).a
        self.n_state = 3 + 9 + 2 + 1 + 3 * self.delay

    def initial_state(self):
        return [0.0] * self.n_state

    def _periods_since(self, t):
        """min(k, delay) for k = t / T: the periods whose controls the delayed reading lacks
        (t is summed period by period, so k is an integer only to rounding: compared with
        half-period margins)."""
        k = t / self.period
        return sum((ca.if_else(k >= j - 0.5, 1.0, 0.0) for j in range(1, self.delay + 1)), ca.SX(0.0))

    def _feedforward(self, t, m, q_ik):
        values = ca.vertcat(*[m[f"measured_{d}"] for d in DOFS])
        rates = ca.vertcat(*[m[f"measured_{d}_rate"] for d in DOFS])
        lag = self._periods_since(t) * self.period
        dofs = values + lag * rates
        inputs = ca.vertcat(dofs, rates, dofs, rates)
        q = q_ik
        for _ in range(self.newton_iterations):
            g, J, _, _ = self.residual(0.0, q, inputs)
            q = q - lu_solve_expr(J, g)
        ok = _finite(q)
        q = ca.if_else(ok, q, q_ik)
        return q, self.rate(0.0, q, inputs), 1.0 - ok

    def _corrections(self, m, state, started):
        load = [m["load_x"], m["load_y"], m["load_z"]]
        lp = (state[12], state[13])
        if self.z_pole is not None:
            load[2], lp = low_pass_expr(self.z_pole, lp, started, load[2])
        out, pid_state = [], []
        for i, (e, r, pid) in enumerate(zip(self.axis_vectors, self.setpoints, self.pids)):
            y = float(e[0]) * load[0] + float(e[1]) * load[1] + float(e[2]) * load[2]   # as numpy's dot
            u, s = pid_update_expr(pid, tuple(state[3 + 3 * i + j] for j in range(3)), started, r, y)
            out.append(u)
            pid_state += list(s)
        return out, pid_state, list(lp)

    def step(self, t, m, state):
        T, d = self.period, self.delay
        started = state[14]
        q_ff, v_ff, failed = self._feedforward(t, m, state[0:3])
        correction, pid_state, lp = self._corrections(m, state, started)
        q_ref = [q_ff[i] + correction[i] / self.sensitivity[i] for i in range(3)]
        q = [m[a] for a, _ in DRIVE_STATES]
        v = [m[r] for _, r in DRIVE_STATES]
        k = t / T
        applied = [state[15 + 3 * j:18 + 3 * j] for j in range(d)]     # a_{k-d} .. a_{k-1}
        for j, a in enumerate(applied):           # over the delay, own controls (none before t = 0)
            seen = k >= d - j - 0.5
            for i in range(3):
                q_new = q[i] + v[i] * T + product(a[i] * T, T) / 2
                q[i], v[i] = ca.if_else(seen, q_new, q[i]), ca.if_else(seen, v[i] + a[i] * T, v[i])
        x = dict(m)
        for i, (angle, rate) in enumerate(DRIVE_STATES):
            x[angle], x[rate] = q[i], v[i]
        u = [2 * self.ws * (v_ff[i] - v[i]) + self.ws ** 2 * (q_ref[i] - q[i]) for i in range(3)]
        u = ca.vertcat(*self.limiter(x, u))
        history = applied[1:] + [u] if d else []
        nxt = ca.vertcat(q_ff, *pid_state, *lp, 1.0, *history)
        return u, nxt, failed
