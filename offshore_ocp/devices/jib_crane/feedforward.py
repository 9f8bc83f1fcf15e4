"""Feedforward + PID for the jib crane in an irregular sea: the industrial scheme that the
MPC is compared with, on the same measurements, delay and drive limiter.

Each controller period k, from what the motion reference unit gave ``delay`` periods ago:

1. **Feedforward**: the vessel's six DOFs extrapolated over the delay with their measured
   rates, q(t_k) ~ q_m + d T q'_m; the quasi-static inverse kinematics of (10.55) at that
   deck position (Newton (10.56) from the previous period's angles,
   ``devices/jib_crane_ik.py``) give the drive angles that hold the load still at r_L0,
   and the implicit function theorem their rates.
2. **Feedback**: the load's measured position error on the three loop axes of section
   10.3.5 (z, radial, tangential) through one PID each, in metres, divided by the drives'
   sensitivities (:func:`~offshore_ocp.control.jib_crane_gains.drive_sensitivities`) into
   angle corrections. The gains are the problem file's (``closed_loop.pid``): the rule
   gains of 10.3.5 assume the document's 100 Hz loop with a stiff servo and destabilise
   the z loop behind a 0.1 s delay and a 10 Hz servo.
3. **Servo**: each drive follows angle_ff + correction with a critically damped law
   a = 2 w_s (v_ff - v) + w_s^2 (q_ref - q) on its state carried over the delay with the
   accelerations this controller has itself applied, then the drives' own limiter.
"""
import numpy as np

from ...control.pid import PID
from .gains import drive_sensitivities
from .loop import LowPass2

DRIVE_STATES = (("drum_angle", "drum_speed"), ("theta", "theta_rate"), ("gamma", "gamma_rate"))
AXES = ("z", "radial", "tangential")


class IkFeedforwardPid:
    """A :class:`~offshore_ocp.control.controller.Controller`: ``(k, measured) -> (drum,
    theta, gamma) accelerations``.

    ``params``: the controller's crane (nominal); ``dof_input``: the ``DofInput`` its model
    was built with; ``record``: (DOF values, rates) as measured, row k + ``offset`` at step k;
    ``limiter(x, u)``: the drives' limiter; ``gains``: {"z", "radial", "tangential"} ->
    :class:`~offshore_ocp.control.jib_crane_gains.LoopGains` (metres of correction per
    metre of error); ``z_filter``: the z measurement's low-pass, rad/s (None: none);
    ``servo_bandwidth``: w_s, rad/s."""

    name = "pid"

    def __init__(self, params, dof_input, record, offset, period, delay_periods, limiter,
                 state_names, gains, z_filter=None, servo_bandwidth=4.0, newton_iterations=3):
        from .ik import ik_functions

        self.residual, self.rate, self.r_L0 = ik_functions(params, dof_input)
        self.values, self.rates = (np.asarray(r, dtype=float) for r in record)
        self.offset, self.period, self.delay = int(offset), float(period), int(delay_periods)
        self.limiter, self.state_names = limiter, tuple(state_names)
        self.ws, self.newton_iterations = float(servo_bandwidth), int(newton_iterations)
        sens = drive_sensitivities(params, dof_input)
        self.axis_vectors = {"z": np.array([0.0, 0.0, 1.0]), "radial": sens["radial"],
                             "tangential": sens["tangential"]}
        self.sensitivity = np.array([sens["drum_angle"], sens["theta"], sens["gamma"]])
        self.gains = {a: gains[a] for a in AXES}
        self.pids = {a: PID(g.kp, g.ki, g.kd, period, derivative_filter=g.derivative_filter)
                     for a, g in self.gains.items()}
        self.z_filter = None if z_filter is None else LowPass2(z_filter, period)
        self.q_ik = np.zeros(3)
        self.applied = []
        self.newton_failures = 0

    def _feedforward(self, k):
        row = min(max(k - self.delay, 0) + self.offset, self.values.shape[0] - 1)
        lag = (k - max(k - self.delay, 0)) * self.period
        dofs = self.values[row] + lag * self.rates[row]
        inputs = np.r_[dofs, self.rates[row], dofs, self.rates[row]]
        q = self.q_ik.copy()
        for _ in range(self.newton_iterations):
            g, J, _, _ = self.residual(0.0, q, inputs)
            try:
                q = q - np.linalg.solve(np.asarray(J), np.asarray(g).ravel())
            except np.linalg.LinAlgError:
                q = self.q_ik
                break
        if not np.all(np.isfinite(q)):
            self.newton_failures += 1
            q = self.q_ik
        self.q_ik = q
        return q, np.asarray(self.rate(0.0, q, inputs)).ravel()

    def __call__(self, k, m):
        q_ff, v_ff = self._feedforward(k)
        load = np.array([m["load_x"], m["load_y"], m["load_z"]])
        if self.z_filter is not None:
            load[2] = self.z_filter(load[2])
        correction = np.empty(3)
        for i, axis in enumerate(AXES):
            e = self.axis_vectors[axis]
            correction[i] = self.pids[axis].update(float(e @ self.r_L0), float(e @ load))
        # hauling in (alpha up) raises the load: the z correction raises it by s_alpha per rad
        q_ref = q_ff + correction / self.sensitivity
        x = np.array([m[n] for n in self.state_names], dtype=float)
        q = np.array([m[a] for a, _ in DRIVE_STATES])
        v = np.array([m[r] for _, r in DRIVE_STATES])
        T = self.period
        for a in self.applied[max(k - self.delay, 0):k]:       # over the delay, own controls
            q = q + v * T + a * T * T / 2
            v = v + a * T
        for i, (a, r) in enumerate(DRIVE_STATES):
            x[self.state_names.index(a)], x[self.state_names.index(r)] = q[i], v[i]
        u = 2 * self.ws * (v_ff - v) + self.ws ** 2 * (q_ref - q)
        u = np.asarray(self.limiter(x, u), dtype=float)
        self.applied.append(u)
        return u
