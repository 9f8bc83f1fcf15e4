"""CasADi twins of the numeric pieces of the jib crane's feedforward + PID: one
:meth:`~offshore_ocp.control.pid.PID.update`, one :class:`~offshore_ocp.devices.jib_crane.loop.LowPass2`
sample and the 3 x 3 linear solve of its Newton step.

Each does the floating-point operations of its numeric original in the same order, so a
controller built from them and compiled into a loop Function gives the numbers of the
Python loop (rounding included) wherever the original's operations are known. The solve
follows LAPACK's dgesv as OpenBLAS, numpy's LAPACK, does it for a small matrix: a
left-looking LU with partial pivoting (the first largest |pivot|), the column below the
pivot scaled by the pivot's reciprocal, then column-oriented triangular solves; another
LAPACK may round the last bit differently.

CasADi simplifies an expression as it is built, and two of its rules change the rounding:
c1 (c2 x) becomes (c1 c2) x and x (1 / y) becomes x / y. :func:`product` is a product
those rules cannot see (a call of a Function that is never inlined).
"""
import math

import casadi as ca

_PRODUCT = []


def product(x, y):
    """x * y rounded once, as numpy rounds it (see the module)."""
    if not _PRODUCT:
        a, b = ca.SX.sym("a"), ca.SX.sym("b")
        _PRODUCT.append(ca.Function("product", [a, b], [a * b], {"never_inline": True}))
    return _PRODUCT[0](x, y)


def _dot(a, b):
    s = 0.0
    for x, y in zip(a, b):
        s = s + x * y
    return s


def _pivot_flags(column):
    """For each candidate row, whether it is the pivot: the first of the largest |value|."""
    mags = [ca.fabs(v) for v in column]
    flags = []
    for i, m in enumerate(mags):
        before = [m > mags[k] for k in range(i)]
        after = [m >= mags[k] for k in range(i + 1, len(mags))]
        flag = ca.SX(1)
        for c in before + after:
            flag = ca.logic_and(flag, c)
        flags.append(flag)
    return flags


def lu_solve_expr(A, b):
    """x with A x = b (A n x n, b n), as ``numpy.linalg.solve`` computes it (see the module)."""
    n = A.shape[0]
    a = [[A[i, j] for j in range(n)] for i in range(n)]
    x = [b[i] for i in range(n)]
    for j in range(n):
        for i in range(1, j):            # the column's part above the diagonal (U)
            a[i][j] = a[i][j] - _dot(a[i][:i], [a[k][j] for k in range(i)])
        if j:
            upper = [a[k][j] for k in range(j)]
            for i in range(j, n):
                a[i][j] = a[i][j] - _dot(a[i][:j], upper)
        flags = _pivot_flags([a[i][j] for i in range(j, n)])
        row_j, x_j = a[j], x[j]
        new_j, new_x = row_j, x_j
        for i in range(n - 1, j, -1):    # the first pivot wins: it is selected last
            new_j = [ca.if_else(flags[i - j], r, c) for r, c in zip(a[i], new_j)]
            new_x = ca.if_else(flags[i - j], x[i], new_x)
        for i in range(j + 1, n):        # the pivot row goes where the pivot was
            a[i] = [ca.if_else(flags[i - j], r, c) for r, c in zip(row_j, a[i])]
            x[i] = ca.if_else(flags[i - j], x_j, x[i])
        a[j], x[j] = new_j, new_x
        reciprocal = 1.0 / a[j][j]
        for i in range(j + 1, n):
            a[i][j] = product(a[i][j], reciprocal)
    for i in range(n):                   # L (unit diagonal), column by column
        for k in range(i + 1, n):
            x[k] = x[k] + (-x[i]) * a[k][i]
    for i in range(n - 1, -1, -1):       # U, column by column
        x[i] = x[i] / a[i][i]
        for k in range(i):
            x[k] = x[k] + (-x[i]) * a[k][i]
    return ca.vertcat(*x)


def pid_update_expr(pid, state, started, setpoint, measurement, u_min=None, u_max=None):
    """One ``pid.update(setpoint, measurement, u_min, u_max)`` of the numeric :class:`PID`
    ``pid`` (its gains, filter, limits and anti-windup) on ``state`` = (integral,
    derivative, previous measurement); ``started``: 0 on the first call (no previous
    measurement, so no derivative). Returns (output, next state). ``setpoint`` is a float."""
    integral, derivative, y_prev = state
    r, y, h = float(setpoint), measurement, pid.dt
    lo = pid.u_min if u_min is None else max(pid.u_min, float(u_min))
    hi = pid.u_max if u_max is None else min(pid.u_max, float(u_max))
    if lo > hi:
        lo = hi = 0.5 * (lo + hi)
    e = r - y
    if pid.kd != 0.0:
        filtered = (pid.tf * derivative - pid.kd * (y - y_prev)) / (pid.tf + h)
        derivative = ca.if_else(started, filtered, derivative)
    v = pid.kp * (pid.b * r - y) + integral + derivative + pid.bias
    # unbounded, u = v and the anti-windup terms are exactly zero: left out
    bounded = math.isfinite(lo) or math.isfinite(hi)
    u = ca.fmin(ca.fmax(v, lo), hi) if bounded else v
    if pid.ki != 0.0:
        step = pid.ki * h * e
        if bounded and pid.anti_windup == "back-calculation":
            step = step + h / pid.tt * (u - v)
        elif bounded and pid.anti_windup == "conditional":
            step = ca.if_else(ca.logic_and(u != v, (v - u) * step > 0), 0.0, step)
        integral = integral + step
    return u, (integral, derivative, y)


def low_pass_expr(a, state, started, x):
    """One sample of :class:`LowPass2` (pole ``a`` per stage) on ``state`` = (y1, y2); the
    first sample (``started`` 0) starts both stages at x. Returns (output, next state)."""
    y1, y2 = (ca.if_else(started, s, x) for s in state)
    y1 = a * y1 + (1 - a) * x
    y2 = a * y2 + (1 - a) * y1
    return y2, (y1, y2)
