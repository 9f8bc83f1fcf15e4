"""Complementary filter of a motion reference unit's channels: each measured value blended
with the integral of its measured rate,

    q_hat_k = a (q_hat_{k-1} + T (r_{k-1} + r_k) / 2) + (1 - a) q_k,    a = exp(-T / tau),

causal, one pass. White noise of std s_q on the values leaves std s_q sqrt((1 - a) / (1 + a))
(x 0.31 for tau = 5 T); the rates' noise s_r enters integrated, as about
s_r T / sqrt(1 - a^2). A signal whose rate is its derivative passes exactly (up to the
trapezoidal rule's error), so the filter adds no lag to the motion itself.
"""
import numpy as np


def complementary_filter(values, rates, dt, time_constant):
    """Filtered values, same shape as ``values`` (samples x channels or samples)."""
    q = np.asarray(values, dtype=float)
    r = np.asarray(rates, dtype=float)
    if q.shape != r.shape or q.shape[0] < 1:
        raise ValueError("values and rates must have the same shape, at least one sample")
    if not time_constant > 0 or not dt > 0:
        raise ValueError("dt and time_constant must be positive")
    a = float(np.exp(-dt / time_constant))
    out = np.empty_like(q)
    out[0] = q[0]
    for k in range(1, q.shape[0]):
        out[k] = a * (out[k - 1] + 0.5 * dt * (r[k - 1] + r[k])) + (1 - a) * q[k]
    return out
