"""Discrete PID controller (P, PI, PD, PID) for a fixed controller period.

Positional form, called once per period h with the set-point r and the measurement y::

    e_k = r_k - y_k
    P_k = kp (b r_k - y_k)                                  (b: set-point weight, default 1)
    D_k = Tf / (Tf + h) D_{k-1} - kd / (Tf + h) (y_k - y_{k-1})
    v_k = P_k + I_k + D_k + bias,      u_k = sat(v_k) = min(max(v_k, u_min), u_max)
    I_{k+1} = I_k + ki h e_k + (anti-windup term)

- The derivative acts on the measurement, not on the error (no kick on a set-point step),
  through a first-order filter ``Tf dD/dt + D = -kd dy/dt`` discretised by the backward
  difference (stable for every Tf >= 0; Tf = 0 is the raw backward difference). The first
  call has no previous measurement and gives D = 0.
- The integral is forward Euler and is held in output units (it already contains ki).
- Anti-windup, ``anti_windup=``:

  * ``"back-calculation"`` (default): I_{k+1} = I_k + ki h e_k + h / Tt (u_k - v_k), which
    bleeds the integral back while the output is saturated, with tracking time Tt
    (default sqrt(Ti Td) for a PID, Ti = kp/ki for a PI, 1/ki for a pure I; Ti and Td as in
    Astrom & Hagglund). The term is exact back-calculation only if h < Tt; Tt is clamped
    to at least h so the correction never overshoots.
  * ``"conditional"`` (conditional integration / clamping): the integral is frozen while
    the output is saturated and the error would push it further into saturation.
  * ``"none"``: plain integration (for comparisons).

The saturation limits can be changed per call (``update(r, y, u_min=..., u_max=...)``):
a drive whose commanded angle is feedforward + correction has correction limits that move
with the feedforward.
"""
import math

import numpy as np

from .pid_law import pid_step

ANTI_WINDUP = ("back-calculation", "conditional", "none")


class PID:
    """Discrete PID with derivative-on-measurement filter, saturation and anti-windup.

    Parameters
    ----------
    kp, ki, kd : proportional gain, integral gain (1/s) and derivative gain (s), so that
        in continuous time u = kp e + ki int(e) dt - kd dy/dt.
    dt : controller period h, s.
    derivative_filter : Tf, s. Default kd / (kp N) with N = 10 (Td / N), or 10 h when kp = 0.
    u_min, u_max : output saturation (default unbounded).
    anti_windup : "back-calculation" (default), "conditional" or "none".
    tracking_time : Tt of back-calculation, s (default see module docstring).
    setpoint_weight : b of the proportional term.
    bias : constant added to the output (u at zero error).
    """

    def __init__(self, kp, ki=0.0, kd=0.0, dt=0.01, *, derivative_filter=None,
                 u_min=-math.inf, u_max=math.inf, anti_windup="back-calculation",
                 tracking_time=None, setpoint_weight=1.0, bias=0.0):
        if not dt > 0:
            raise ValueError("dt must be positive")
        if anti_windup not in ANTI_WINDUP:
            raise ValueError(f"anti_windup {anti_windup!r}: expected one of {', '.join(ANTI_WINDUP)}")
        if u_min > u_max:
            raise ValueError("u_min > u_max")
        self.kp, self.ki, self.kd, self.dt = float(kp), float(ki), float(kd), float(dt)
        if derivative_filter is None:
            derivative_filter = self.kd / (10.0 * self.kp) if self.kp > 0 else 10.0 * self.dt
        if derivative_filter < 0:
            raise ValueError("derivative_filter must be >= 0")
        self.tf = float(derivative_filter)
        self.u_min, self.u_max = float(u_min), float(u_max)
        self.anti_windup = anti_windup
        if tracking_time is None:
            if self.ki > 0 and self.kp > 0:
                ti = self.kp / self.ki
                td = self.kd / self.kp
                tracking_time = math.sqrt(ti * td) if td > 0 else ti
            elif self.ki > 0:
                tracking_time = 1.0 / self.ki
            else:
                tracking_time = math.inf
        self.tt = max(float(tracking_time), self.dt)
        self.b = float(setpoint_weight)
        self.bias = float(bias)
        self.reset()

    @property
    def kind(self):
        return "".join(c for c, k in (("P", self.kp), ("I", self.ki), ("D", self.kd)) if k != 0) or "0"

    def reset(self, integral=0.0, measurement=None):
        """Clear the controller's memory: integral, derivative filter, previous measurement."""
        self.integral = float(integral)
        self.derivative = 0.0
        self.y_prev = None if measurement is None else float(measurement)
        self.v = 0.0          # last unsaturated output
        self.u = 0.0          # last output
        self.saturated = False

    def update(self, setpoint, measurement, u_min=None, u_max=None):
        """One controller period: the output for set-point r and measurement y (the law of
        ``control/pid_law.py`` on numbers)."""
        y = float(measurement)
        started = self.y_prev is not None
        memory = (self.integral, self.derivative, self.y_prev if started else y)
        u, (integral, derivative, _), v = pid_step(self, memory, float(started), setpoint, y, u_min, u_max)
        u, v = float(u), float(v)
        self.integral, self.derivative, self.y_prev = float(integral), float(derivative), y
        self.saturated = u != v
        self.v, self.u = v, u
        return u

    __call__ = update

    def __repr__(self):
        return (f"PID(kp={self.kp:g}, ki={self.ki:g}, kd={self.kd:g}, dt={self.dt:g}, tf={self.tf:g}, "
                f"limits=({self.u_min:g}, {self.u_max:g}), anti_windup={self.anti_windup!r})")


def first_order_loop_reference(K, tau, kp, dt, n, r=1.0, y0=0.0):
    """Exact samples y_k of the first-order plant tau y' = -y + K u (zero-order hold of u)
    under the discrete P controller u_k = kp (r - y_k): a reference for tests.

    y_{k+1} = a y_k + K (1 - a) u_k, a = exp(-h / tau)  =>  y_k = y_inf + (y0 - y_inf) lam^k,
    lam = a - K kp (1 - a), y_inf = K kp r / (1 + K kp).
    """
    a = math.exp(-dt / tau)
    lam = a - K * kp * (1 - a)
    y_inf = K * kp * r / (1 + K * kp)
    k = np.arange(n)
    return y_inf + (y0 - y_inf) * lam ** k


def pi_step_expr(integral, setpoint, measurement, lo, hi, kp, ki, dt, bias=0.0):
    """Symbolic (CasADi) form of one :meth:`PID.update` of a PI with back-calculation
    anti-windup and unit set-point weight, for controllers compiled into a loop Function.

    Returns (u, next integral, unsaturated v). Tracking time ``Tt = kp / ki`` (at least
    ``dt``) as in :class:`PID`. Works on floats too (``ca.fmin`` / ``ca.fmax``).
    """
    import casadi as ca

    e = setpoint - measurement
    v = kp * e + integral + bias
    u = ca.fmin(ca.fmax(v, lo), hi)
    tt = max(kp / ki, dt) if ki > 0 else math.inf
    step = ki * dt * e + (dt / tt * (u - v) if ki > 0 else 0.0)
    return u, integral + step, v
