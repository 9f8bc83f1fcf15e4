"""Heave-compensation controllers for the A-frame's drum, each a
:class:`~offshore_ocp.control.controller.Controller`, ``controller(k, measured) -> drum
acceleration`` at the controller's rate.

What every controller is given at step k (the ``measured`` dict, ``delay`` periods old):
the plant's state (load position and velocity, drum angle and speed) and the motion
reference unit's pulley position, velocity and acceleration at sample k - delay.

- :class:`MpcController`: receding-horizon multiple shooting (``control/mpc.py``) on its
  own model of the A-frame, the pulley's motion over the horizon from a predictor; the
  delayed state is first carried forward over the delay with the model and the controls
  it has itself applied since.
- :class:`FeedforwardPid`: the industrial standard. Rope speed = feedforward of the
  pulley's velocity along the rope (extrapolated over the delay by the measured
  acceleration) + PID on the load's depth error; an inner speed loop turns the drum-speed
  error into acceleration (the drum speed carried over the delay by the accelerations it
  has itself applied); both clamped to the drive limits.
- :class:`OpenLoopDrive`: a drum-acceleration sequence computed beforehand (the
  open-loop optimal drive), replayed without feedback.
"""
import time

import numpy as np

from .pid import PID


def braking_speed(position, speed, period, position_max, accel_max):
    """The largest speed v1 at the end of the period (accelerations held per period) from
    which the drive can still stop before ``position_max`` braking at ``accel_max``:
    position + (speed + v1) T / 2 + v1^2 / (2 A) + v1 T / 2 <= position_max (the last
    term covers the braking being quantised into periods)."""
    A, T = accel_max, period
    room = position_max - position - speed * T / 2
    return A * (-T + np.sqrt(T * T + 2 * max(room, 0.0) / A)) if room >= 0 else room / T


def clamp_acceleration(a, speed, period, speed_max, accel_max, position=None, position_max=None):
    """The acceleration nearest a that keeps |speed + a T| <= speed_max and |a| <= accel_max
    (and, given ``position`` and ``position_max``, |position| <= position_max: the speed
    limit tightened by :func:`braking_speed` on both sides)."""
    a = min(max(a, -accel_max), accel_max)
    up = down = speed_max
    if position is not None and position_max is not None:
        up = min(up, braking_speed(position, speed, period, position_max, accel_max))
        down = min(down, braking_speed(-position, -speed, period, position_max, accel_max))
    hi = (up - speed) / period
    lo = (-down - speed) / period
    # the speed (and braking) window first, then the acceleration limit, which always holds
    return float(min(max(min(max(a, lo), hi), -accel_max), accel_max))


class Idle:
    """The drives at rest (zero accelerations): the reference the others are measured by."""

    name = "idle"

    def __init__(self, n_controls=1):
        self.zero = np.zeros(int(n_controls))

    def __call__(self, k, measured):
        return self.zero


class OpenLoopDrive:
    name = "open-loop"

    def __init__(self, accelerations):
        a = np.asarray(accelerations, dtype=float)
        self.accelerations = a.reshape(a.shape[0], -1)     # one row per period

    def __call__(self, k, measured):
        a = self.accelerations
        return a[k] if k < a.shape[0] else np.zeros(a.shape[1])


class FeedforwardPid:
    """Feedforward of the pulley's motion + PID on the depth error + a speed loop.

    ``gains``: kp [1/s], ki [1/s^2], kd [-] of the rope-speed correction from the depth
    error; ``speed_gain`` [1/s] of the inner loop (drum acceleration per speed error)."""

    name = "pid"

    def __init__(self, params, period, delay_periods, target_depth, speed_max, accel_max,
                 kp=0.02, ki=0.0, kd=0.0, speed_gain=10.0):
        self.r = params.drum_radius
        self.period, self.delay = float(period), int(delay_periods)
        self.target = float(target_depth)
        self.speed_max, self.accel_max = speed_max / self.r, accel_max / self.r
        self.speed_gain = float(speed_gain)
        self.pid = PID(kp, ki, kd, period, derivative_filter=period if kd else None)
        self.applied = []

    def __call__(self, k, m):
        lag = self.delay * self.period
        pulley = np.array([m["pulley_x"], m["pulley_y"], m["pulley_z"]])
        velocity = np.array([m["pulley_vx"], m["pulley_vy"], m["pulley_vz"]])
        accel = np.array([m["pulley_ax"], m["pulley_ay"], m["pulley_az"]])
        velocity_now = velocity + accel * lag                 # over the measurement delay
        load = np.array([m["load_x"], m["load_y"], m["load_z"]])
        rope = pulley - load
        direction = rope / np.linalg.norm(rope)
        # d|SL|/dt = e.(v_S - v_L): pay out what the pulley rises along the rope
        feedforward = -float(direction @ velocity_now) / self.r
        correction = self.pid.update(0.0, self.target - m["load_z"]) / self.r   # haul in if low
        speed_ref = min(max(feedforward - correction, -self.speed_max), self.speed_max)
        # the drum's speed now: the delayed reading plus what this controller has applied since
        speed = m["drum_speed"] + self.period * sum(self.applied[max(k - self.delay, 0):k])
        a_ff = -float(direction @ accel) / self.r            # the rope acceleration to follow
        a = clamp_acceleration(a_ff + self.speed_gain * (speed_ref - speed), speed, self.period,
                               self.speed_max, self.accel_max)
        self.applied.append(a)
        return a


class MpcController:
    """Receding horizon on the controller's model with a predicted vessel or pulley motion.

    ``horizon``: a :class:`~offshore_ocp.control.mpc.RecedingHorizon` whose stage inputs
    are the motion; ``predictor.predict(k, n)`` gives the motion from sample k on (two
    arrays, values and rates), ``inputs_from`` turns them into the horizon's inputs;
    ``step_model``: Function (x, u, p) -> x over one period (the delay carry-forward);
    ``limiter(x, u) -> u``: the drive's own limiter, applied to the solver's answer.
    A solve that fails is answered by the last converged plan, shifted by the steps since."""

    name = "mpc"

    def __init__(self, horizon, predictor, step_model, delay_periods, state_names, limiter,
                 inputs_from):
        self.horizon, self.predictor, self.step_model = horizon, predictor, step_model
        self.delay = int(delay_periods)
        self.state_names = tuple(state_names)
        self.limiter, self.inputs_from = limiter, inputs_from
        self.applied = []
        self.failures = 0
        self.fallbacks = 0                  # failed solves answered by the last plan
        self._plan, self._plan_age = None, 0
        self.largest_clamp = 0.0
        self.record = None                  # a ControllerRecord (control/compiled_mpc.py), when asked
        self.step_success, self.step_budget_cut = [], []
        self.prediction_times = []          # s per step, the predictor's call
        nu = horizon.model.nu
        self._zero = np.zeros(nu)

    def __call__(self, k, m):
        N, d = self.horizon.N, self.delay
        x = np.array([m[n] for n in self.state_names])
        seen = max(k - d, 0)
        start = time.perf_counter()
        values, rates = self.predictor.predict(seen, d + N)
        self.prediction_times.append(time.perf_counter() - start)
        inputs = self.inputs_from(values, rates)            # intervals seen .. seen + d + N - 1
        pf = self.horizon.fixed_values
        for j in range(k - seen):                            # carry the delayed state to now
            u = self.applied[seen + j] if seen + j < len(self.applied) else self._zero
            x = np.asarray(self.step_model(x, u, self.horizon.model_params(pf, inputs[:, j]))).ravel()
        motion = inputs[:, k - seen:k - seen + N]
        u, info = self.horizon.solve(x, motion)
        self.step_success.append(bool(info["success"]))
        self.step_budget_cut.append(bool(info.get("budget_cut", False)))
        if info["success"]:
            self._plan, self._plan_age = self.horizon.predicted()[1], 0
        else:
            # a failed solve: follow the last converged plan, one interval on, while it lasts
            self.failures += 1
            if info.get("fell_back"):           # the horizon applied its prepared plan itself
                self.fallbacks += 1
            elif self._plan is not None and self._plan_age + 1 < self._plan.shape[1]:
                self._plan_age += 1
                u = self._plan[:, self._plan_age]
                self.fallbacks += 1
        limited = np.asarray(self.limiter(x, u), dtype=float).reshape(-1)
        self.largest_clamp = max(self.largest_clamp, float(np.abs(limited - u).max()))
        self.applied.append(limited)
        if self.record is not None:
            self.record.append(x, motion, limited)
        return limited
