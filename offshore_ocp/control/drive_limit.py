"""A drive's own limiter in CasADi operations (SX, MX, or numbers): the acceleration nearest
the one asked for that keeps the drive within its speed and acceleration limits and, given
a position limit, stops it in time before that limit.

The acceleration is held per controller period T, so after one period the speed is
speed + a T. The braking speed is the largest speed v1 at the end of the period from which
the drive still stops before ``position_max`` braking at ``accel_max``:

    position + (speed + v1) T / 2 + v1^2 / (2 A) + v1 T / 2 <= position_max,

the last term covering the braking being quantised into periods. Past the limit (no room
left) it is the speed that returns to it within one period.
"""
import casadi as ca


def braking_speed(position, speed, period, position_max, accel_max):
    A, T = accel_max, period
    room = position_max - position - speed * T / 2
    braking = A * (-T + ca.sqrt(T * T + 2 * ca.fmax(room, 0.0) / A))
    return ca.if_else(room >= 0, braking, room / T)


def clamp_acceleration(a, speed, period, speed_max, accel_max, position=None, position_max=None):
    """The acceleration nearest ``a`` with |speed + a T| <= speed_max and |a| <= accel_max (and,
    given ``position`` and ``position_max``, the speed window tightened by
    :func:`braking_speed` on both sides)."""
    a = ca.fmin(ca.fmax(a, -accel_max), accel_max)
    up = down = speed_max
    if position is not None and position_max is not None:
        up = ca.fmin(up, braking_speed(position, speed, period, position_max, accel_max))
        down = ca.fmin(down, braking_speed(-position, -speed, period, position_max, accel_max))
    hi = (up - speed) / period
    lo = (-down - speed) / period
    # the speed (and braking) window first, then the acceleration limit, which always holds
    return ca.fmin(ca.fmax(ca.fmin(ca.fmax(a, lo), hi), -accel_max), accel_max)
