"""The A-frame's feedforward + PID heave compensator, the industrial standard, written with
CasADi operations: a law of the loop engine (``control/loop_engine.py``), so ``ocp
simulate`` and an operability study's cases run it compiled with the plant.

Rope speed = feedforward of the pulley's velocity along the rope (d|SL|/dt = e.(v_S - v_L):
pay out what the pulley rises along the rope), extrapolated over the delay by the measured
acceleration, + PID on the load's depth error (haul in if low; derivative on the
measurement through the backward-difference filter of :class:`~offshore_ocp.control.pid.PID`,
no output limits, so no anti-windup term), clamped to the speed limit. An inner speed loop
turns the drum-speed error into acceleration, on top of the rope acceleration to follow;
the drum speed is the delayed reading carried over the delay by the accelerations the law
has itself applied. The result is clamped to the drive limits
(:func:`~offshore_ocp.control.drive_limits.clamp_acceleration`).

``kp`` [1/s], ``ki`` [1/s^2], ``kd`` [-]: the rope-speed correction from the depth error;
``speed_gain`` [1/s]: drum acceleration per drum-speed error.

State: [integral, derivative, previous measurement, started, the last ``delay``
accelerations applied (oldest first)].
"""
import casadi as ca

from ...control.drive_limits import clamp_acceleration


class FeedforwardPid:
    """``step(t, m, state) -> (drum acceleration, next state, log)``; ``m`` holds the plant's
    states (load_x/y/z, drum_speed) and the MRU's pulley_{x,y,z}, pulley_v{x,y,z},
    pulley_a{x,y,z} of the period the controller sees."""

    name = "pid"
    log_names = ("speed_reference",)

    def __init__(self, params, period, delay_periods, target_depth, speed_max, accel_max,
                 kp=0.02, ki=0.0, kd=0.0, speed_gain=10.0):
        self.r = float(params.drum_radius)
        self.period, self.delay = float(period), int(delay_periods)
        self.target = float(target_depth)
        self.speed_max, self.accel_max = speed_max / self.r, accel_max / self.r
        self.kp, self.ki, self.kd = float(kp), float(ki), float(kd)
        self.tf = self.period            # the derivative filter's time constant
        self.speed_gain = float(speed_gain)
        self.n_state = 4 + self.delay

    def initial_state(self):
        return [0.0] * self.n_state

    def _pid(self, y, state):
        """One PID.update(0, y): (output, next integral, next derivative); the next previous
        measurement is ``y`` itself."""
        integral, derivative, y_prev, started = state[0], state[1], state[2], state[3]
        h = self.period
        if self.kd:
            filtered = (self.tf * derivative - self.kd * (y - y_prev)) / (self.tf + h)
            derivative = ca.if_else(started > 0.5, filtered, derivative)
        v = -self.kp * y + integral + derivative
        return v, integral + self.ki * h * (-y), derivative

    def step(self, t, m, state):
        T, r = self.period, self.r
        lag = self.delay * T
        pulley = ca.vertcat(m["pulley_x"], m["pulley_y"], m["pulley_z"])
        velocity = ca.vertcat(m["pulley_vx"], m["pulley_vy"], m["pulley_vz"])
        accel = ca.vertcat(m["pulley_ax"], m["pulley_ay"], m["pulley_az"])
        rope = pulley - ca.vertcat(m["load_x"], m["load_y"], m["load_z"])
        direction = rope / ca.norm_2(rope)
        feedforward = -ca.dot(direction, velocity + accel * lag) / r
        y = self.target - m["load_z"]
        pid, integral, derivative = self._pid(y, state)
        speed_ref = ca.fmin(ca.fmax(feedforward - pid / r, -self.speed_max), self.speed_max)
        applied = [state[4 + i] for i in range(self.delay)]
        # the delayed reading plus what has been applied since (only periods after t = 0)
        k = t / T
        since = sum((ca.if_else(k - self.delay + i >= 0, applied[i], 0.0) for i in range(self.delay)),
                    ca.SX(0))
        speed = m["drum_speed"] + T * since
        a_ff = -ca.dot(direction, accel) / r
        a = clamp_acceleration(a_ff + self.speed_gain * (speed_ref - speed), speed, T,
                                    self.speed_max, self.accel_max)
        history = ca.vertcat(*applied[1:], a) if self.delay else ca.SX(0, 1)
        nxt = ca.vertcat(integral, derivative, y, 1.0, history)
        return a, nxt, speed_ref
