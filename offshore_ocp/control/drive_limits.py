"""The drives' limiter, written once in CasADi operations: evaluated on SX or MX it is part
of a controller's graph (a law of the loop engine, a generated step); on numbers
(:func:`clamped_acceleration`) it gives the same floats, the operations being the same.

A drive's acceleration a is held over a period T. The limiter keeps the speed at the
period's end within +-speed_max and a within +-accel_max; given a position limit it also
tightens the speed window so that the drive can still brake in time
(:func:`braking_speed`). The speed window goes first, then the acceleration limit, which
therefore always holds.
"""
import casadi as ca


def braking_speed(position, speed, period, position_max, accel_max):
    """The largest speed v1 at the end of the period (accelerations held per period) from
    which the drive can still stop before ``position_max`` braking at ``accel_max``:
    position + (speed + v1) T / 2 + v1^2 / (2 A) + v1 T / 2 <= position_max (the last
    term covers the braking being quantised into periods). Past the limit already, the
    speed that returns to it within one period."""
    A, T = accel_max, period
    room = position_max - position - speed * T / 2
    braking = A * (-T + ca.sqrt(T * T + 2 * ca.fmax(room, 0.0) / A))
    return ca.if_else(room >= 0, braking, room / T)


def clamp_acceleration(a, speed, period, speed_max, accel_max, position=None, position_max=None):
    """The acceleration nearest a that keeps |speed + a T| <= speed_max and |a| <= accel_max
    (and, given ``position`` and ``position_max``, |position| <= position_max: the speed
    limit tightened by :func:`braking_speed` on both sides)."""
    a = ca.fmin(ca.fmax(a, -accel_max), accel_max)
    up = down = speed_max
    if position is not None and position_max is not None:
        up = ca.fmin(up, braking_speed(position, speed, period, position_max, accel_max))
        down = ca.fmin(down, braking_speed(-position, -speed, period, position_max, accel_max))
    hi = (up - speed) / period
    lo = (-down - speed) / period
    return ca.fmin(ca.fmax(ca.fmin(ca.fmax(a, lo), hi), -accel_max), accel_max)


def clamped_acceleration(a, speed, period, speed_max, accel_max, position=None, position_max=None):
    """:func:`clamp_acceleration` on numbers, as a float."""
    args = [float(v) for v in (a, speed, period, speed_max, accel_max)]
    if position is not None and position_max is not None:
        return float(clamp_acceleration(*args, float(position), float(position_max)))
    return float(clamp_acceleration(*args))
