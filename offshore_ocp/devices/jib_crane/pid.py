"""Feedforward + PID for the jib crane in an irregular sea: the industrial scheme that the
MPC is compared with, on the same measurements, delay and drive limiter. A law of the loop
engine (``control/loop_engine.py``) in CasADi operations: ``ocp simulate`` steps it from
Python, an operability study compiles it with the plant and maps it over cases.

Each controller period k, from what the motion reference unit and the crane's sensors gave
``delay`` periods ago:

1. **Feedforward** (``feedforward.py``): the drive angles and rates of the quasi-static
   inverse kinematics at the deck position extrapolated over the delay.
2. **Feedback**: the load's measured position error on the three loop axes of section
   10.3.5 (z, radial, tangential) through one PID each (``control/pid_law.py``), in metres,
   divided by the drives' sensitivities (:func:`~offshore_ocp.devices.jib_crane.gains.drive_sensitivities`)
   into angle corrections; the z measurement through a critically damped low-pass
   (``loop.LowPass2``). The gains are the problem file's (``closed_loop.pid``): the rule
   gains of 10.3.5 assume the document's 100 Hz loop with a stiff servo and destabilise
   the z loop behind a 0.1 s delay and a 10 Hz servo.
3. **Servo**: each drive follows angle_ff + correction with a critically damped law
   a = 2 w_s (v_ff - v) + w_s^2 (q_ref - q) on its state carried over the delay with the
   accelerations this law has itself applied, then the drives' own limiter (``limiter.py``).

Memory: [IK solution (3), per axis (z, radial, tangential) the PID's integral, derivative
and previous measurement (9), the z low-pass's two stages (2), started (1), the last
``delay`` applied accelerations, oldest first (3 per period)]. Log: whether the IK's Newton
iterate was not finite this period (its last solution kept).
"""
import casadi as ca
import numpy as np

from ...control.pid import PID
from ...control.pid_law import pid_step
from .feedforward import IkFeedforward
from .gains import drive_sensitivities
from .loop import LowPass2, low_pass_stages

DRIVE_STATES = (("drum_angle", "drum_speed"), ("theta", "theta_rate"), ("gamma", "gamma_rate"))
AXES = ("z", "radial", "tangential")


class FeedforwardPid:
    """``step(t, m, memory) -> ((drum, theta, gamma) accelerations, next memory, log)``;
    ``m`` holds the plant's states and the feedforward's ``SENSORS`` of the period the law
    sees. ``params``: the controller's crane (nominal); ``dof_input``: the ``DofInput`` its
    model was built with; ``limiter(x, u)``: the drives' limiter on the states by name;
    ``gains``: {"z", "radial", "tangential"} -> :class:`~offshore_ocp.devices.jib_crane.gains.LoopGains`
    (metres of correction per metre of error); ``z_filter``: the z measurement's low-pass,
    rad/s (None: none); ``servo_bandwidth``: w_s, rad/s."""

    name = "pid"
    log_names = ("newton_failure",)

    def __init__(self, params, dof_input, period, delay_periods, limiter, gains, z_filter=None,
                 servo_bandwidth=4.0, newton_iterations=3):
        self.feedforward = IkFeedforward(params, dof_input, newton_iterations)
        self.period, self.delay = float(period), int(delay_periods)
        self.limiter, self.ws = limiter, float(servo_bandwidth)
        sens = drive_sensitivities(params, dof_input)
        axes = {"z": np.array([0.0, 0.0, 1.0]), "radial": sens["radial"], "tangential": sens["tangential"]}
        self.axis_vectors = [axes[a] for a in AXES]
        self.setpoints = [float(e @ self.feedforward.r_L0) for e in self.axis_vectors]
        self.sensitivity = [sens["drum_angle"], sens["theta"], sens["gamma"]]
        self.gains = {a: gains[a] for a in AXES}
        self.pids = [PID(gains[a].kp, gains[a].ki, gains[a].kd, period, derivative_filter=gains[a].derivative_filter)
                     for a in AXES]
        self.z_pole = None if z_filter is None else LowPass2(z_filter, period).a
        self.n_state = 3 + 9 + 2 + 1 + 3 * self.delay

    def initial_state(self):
        return [0.0] * self.n_state

    def _periods_since(self, t):
        """min(k, delay) for k = t / T: the periods whose commands the delayed reading lacks
        (t is summed period by period, so k is an integer only to rounding: compared with
        half-period margins)."""
        k = t / self.period
        return sum((ca.if_else(k >= j - 0.5, 1.0, 0.0) for j in range(1, self.delay + 1)), ca.SX(0.0))

    def _corrections(self, m, memory, started):
        """The three loops' outputs (m), their next memories and the low-pass's."""
        load = [m["load_x"], m["load_y"], m["load_z"]]
        stages = (memory[12], memory[13])
        if self.z_pole is not None:
            # the first sample starts both stages at the measurement
            y1, y2 = (ca.if_else(started, s, load[2]) for s in stages)
            stages = low_pass_stages(self.z_pole, y1, y2, load[2])
            load[2] = stages[1]
        out, pid_memory = [], []
        for i, (e, r, pid) in enumerate(zip(self.axis_vectors, self.setpoints, self.pids)):
            y = float(e[0]) * load[0] + float(e[1]) * load[1] + float(e[2]) * load[2]
            u, s, _ = pid_step(pid, tuple(memory[3 + 3 * i + j] for j in range(3)), started, r, y)
            out.append(u)
            pid_memory += list(s)
        return out, pid_memory, list(stages)

    def _carried(self, t, m, applied):
        """The drives' angles and rates carried from the delayed reading to now with the
        accelerations applied since (none before t = 0)."""
        T, d = self.period, self.delay
        q = [m[a] for a, _ in DRIVE_STATES]
        v = [m[r] for _, r in DRIVE_STATES]
        k = t / T
        for j, a in enumerate(applied):                  # a_{k-d} .. a_{k-1}
            seen = k >= d - j - 0.5
            for i in range(3):
                q[i], v[i] = (ca.if_else(seen, q[i] + v[i] * T + a[i] * T * T / 2, q[i]),
                              ca.if_else(seen, v[i] + a[i] * T, v[i]))
        return q, v

    def step(self, t, m, memory):
        d = self.delay
        started = memory[14]
        q_ff, v_ff, failed = self.feedforward(self._periods_since(t) * self.period, m, memory[0:3])
        correction, pid_memory, stages = self._corrections(m, memory, started)
        # hauling in (alpha up) raises the load: the z correction raises it by s_alpha per rad
        q_ref = [q_ff[i] + correction[i] / self.sensitivity[i] for i in range(3)]
        applied = [memory[15 + 3 * j:18 + 3 * j] for j in range(d)]
        q, v = self._carried(t, m, applied)
        x = dict(m)
        for i, (angle, rate) in enumerate(DRIVE_STATES):
            x[angle], x[rate] = q[i], v[i]
        u = [2 * self.ws * (v_ff[i] - v[i]) + self.ws ** 2 * (q_ref[i] - q[i]) for i in range(3)]
        u = ca.vertcat(*self.limiter(x, u))
        history = applied[1:] + [u] if d else []
        return u, ca.vertcat(q_ff, *pid_memory, *stages, 1.0, *history), failed
