"""The jib crane drives' limiter (``simulate.limiter_for``) written with CasADi operations:
each drive's acceleration clamped to its rate and acceleration limits, and theta, gamma
braked in time to stay within the element's angle limit, as
:func:`~offshore_ocp.control.heave_controllers.clamp_acceleration` does (same operations,
same order)."""
import casadi as ca

from .simulate import DRIVES, closed_loop_limits


def braking_speed_expr(position, speed, period, position_max, accel_max):
    """Symbolic :func:`~offshore_ocp.control.heave_controllers.braking_speed`."""
    A, T = accel_max, period
    room = position_max - position - speed * T / 2
    braking = A * (-T + ca.sqrt(T * T + 2 * ca.fmax(room, 0.0) / A))
    return ca.if_else(room >= 0, braking, room / T)


def clamp_acceleration_expr(a, speed, period, speed_max, accel_max, position=None, position_max=None):
    """Symbolic :func:`~offshore_ocp.control.heave_controllers.clamp_acceleration`."""
    a = ca.fmin(ca.fmax(a, -accel_max), accel_max)
    up = down = speed_max
    if position is not None and position_max is not None:
        up = ca.fmin(up, braking_speed_expr(position, speed, period, position_max, accel_max))
        down = ca.fmin(down, braking_speed_expr(-position, -speed, period, position_max, accel_max))
    hi = (up - speed) / period
    lo = (-down - speed) / period
    return ca.fmin(ca.fmax(ca.fmin(ca.fmax(a, lo), hi), -accel_max), accel_max)


class SymbolicLimiter:
    """``limiter(x, u)`` on symbolic states (a dict by name) and accelerations (drum,
    theta, gamma) for the problem file's drive limits."""

    def __init__(self, cfg, params):
        self.limits, self.angle = closed_loop_limits(cfg, params)
        self.period = cfg.closed_loop.period_s

    def __call__(self, x, u):
        out = []
        # the drum has no angle limit; theta and gamma brake before the element's
        for i, (angle, (_, rate), (rate_max, accel_max)) in enumerate(zip((None, "theta", "gamma"), DRIVES,
                                                                        self.limits)):
            position = None if angle is None else x[angle]
            out.append(clamp_acceleration_expr(u[i], x[rate], self.period, rate_max, accel_max,
                                               position, None if angle is None else self.angle))
        return out

