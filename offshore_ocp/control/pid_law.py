"""One period of the discrete PID of :class:`~offshore_ocp.control.pid.PID` in CasADi
operations, the one implementation of its law: laws of the loop engine
(``control/loop_engine.py``) call it on symbols, ``PID.update`` on numbers. The gains,
derivative filter, output limits and anti-windup are a ``PID``'s (see there for the
equations); the memory is (integral, derivative, previous measurement).

``started`` is 0 on the first period (no previous measurement, so no derivative), 1 after.
Without output limits the anti-windup terms are exactly zero and are left out.
"""
import math

import casadi as ca


def pid_step(pid, memory, started, setpoint, measurement, u_min=None, u_max=None):
    """(output, next memory, unsaturated output) of one period of ``pid``; ``setpoint`` and
    the limits are numbers, ``measurement`` and ``memory`` symbolic or numbers (then the
    results are CasADi numbers: :meth:`~offshore_ocp.control.pid.PID.update` takes them)."""
    integral, derivative, y_prev = memory
    r, y, h = float(setpoint), measurement, pid.dt
    lo = pid.u_min if u_min is None else max(pid.u_min, float(u_min))
    hi = pid.u_max if u_max is None else min(pid.u_max, float(u_max))
    if lo > hi:                      # limits crossed: the output is their middle
        lo = hi = 0.5 * (lo + hi)
    e = r - y
    if pid.kd != 0.0:
        filtered = (pid.tf * derivative - pid.kd * (y - y_prev)) / (pid.tf + h)
        derivative = ca.if_else(started, filtered, derivative)
    v = pid.kp * (pid.b * r - y) + integral + derivative + pid.bias
    bounded = math.isfinite(lo) or math.isfinite(hi)
    u = ca.fmin(ca.fmax(v, lo), hi) if bounded else v
    if pid.ki != 0.0:
        step = pid.ki * h * e
        if bounded and pid.anti_windup == "back-calculation":
            step = step + h / pid.tt * (u - v)
        elif bounded and pid.anti_windup == "conditional":
            step = ca.if_else(ca.logic_and(u != v, (v - u) * step > 0), 0.0, step)
        integral = integral + step
    return u, (integral, derivative, y), v
