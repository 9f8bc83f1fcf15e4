"""A motion given as numbers per interval: the cubic Hermite curve through its values and
rates at an interval's two ends.

Over an interval <0, h>, with s = tau / h in [0, 1],

    q(tau) = h00 q_0 + h h10 q'_0 + h01 q_1 + h h11 q'_1,
    h00 = 2s^3 - 3s^2 + 1, h10 = s^3 - 2s^2 + s, h01 = -2s^3 + 3s^2, h11 = s^3 - s^2,

C1 across intervals, with an error of h^4 max|q''''| / 384 inside one. The pulley's path
(``pulley_input.py``, 3 coordinates) and the vessel's six DOFs (``dof_input.py``) are both
this curve; an interval's inputs are (q_0, q'_0, q_1, q'_1), each of the motion's width.
"""
import numpy as np


def hermite_basis(s):
    return (2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, s**3 - s**2)


def hermite_basis_rate(s):
    return (6 * s**2 - 6 * s, 3 * s**2 - 4 * s + 1, -6 * s**2 + 6 * s, 3 * s**2 - 2 * s)


def hermite_curve(tau, h, q0, v0, q1, v1):
    """q(tau) of the curve through (q0, v0) at 0 and (q1, v1) at h."""
    a, b, c, d = hermite_basis(tau / h)
    return a * q0 + h * b * v0 + c * q1 + h * d * v1


def hermite_rate(tau, h, q0, v0, q1, v1):
    """dq/dtau of the same curve."""
    a, b, c, d = hermite_basis_rate(tau / h)
    return (a * q0 + c * q1) / h + b * v0 + d * v1


def interval_inputs(values, rates, width):
    """The inputs of N intervals from a motion's values and rates at the N + 1 nodes
    ((N+1) x width each): shape 4 width x N, (q_0, q'_0, q_1, q'_1) per column."""
    q = np.asarray(values, dtype=float)
    r = np.asarray(rates, dtype=float)
    if q.shape != r.shape or q.ndim != 2 or q.shape[1] != width or q.shape[0] < 2:
        raise ValueError(f"values and rates must both be (N + 1) x {width} with N >= 1")
    return np.vstack([q[:-1].T, r[:-1].T, q[1:].T, r[1:].T])


def with_interval_starts(grid, inputs):
    """The parameters of a sampled motion's N intervals: each interval's start time (the
    first N of the N + 1 node times ``grid``) above its inputs."""
    grid = np.asarray(grid, dtype=float)
    return np.vstack([grid[:-1].reshape(1, -1), inputs])
