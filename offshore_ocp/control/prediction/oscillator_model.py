"""A sum of damped oscillators driven by filtered noise, sampled, with its steady-state
Kalman filter.

Mode i is a resonator driven by a second, identical resonator excited by white noise:

    p_i'' + 2 zeta_i w_i p_i' + w_i^2 p_i = u_i,    u_i'' + 2 zeta_i w_i u_i' + w_i^2 u_i = q_i xi,

state (p_i, v_i, u_i, u_i'). A resonator on white noise alone would have a rough rate (its
density falls as w^-2 above the peak, and its sampled rate jumps by more than an MRU's
noise every step); the measured sea motion is far smoother (a JONSWAP tail times the
vessel's RAOs), and the cascade's density, falling as w^-8, follows it. q_i is set so that
the mode's stationary variance (the Lyapunov equation's solution) is the identified one.
The channel's value is sum p_i, its rate sum v_i, its acceleration
sum (u_i - w_i^2 p_i - 2 zeta_i w_i v_i): one state's consequences, so the predicted rate
is the predicted value's derivative exactly.

Sampling with period T: A = expm(F T) and the process noise covariance
Q = int_0^T e^(F s) G G^T e^(F^T s) ds by Van Loan's method (Van Loan, IEEE Trans. Autom.
Control 23, 1978). The steady-state gain comes from the discrete algebraic Riccati
equation for the prior covariance P: K = P C^T (C P C^T + R)^-1, with the update
x+ = x- + K (y - C x-).
"""
from dataclasses import dataclass

import numpy as np
from scipy import linalg


@dataclass(frozen=True)
class SampledOscillators:
    """x_{k+1} = A x_k + w_k, y_k = C x_k + e_k; K the steady-state gain; ``value``,
    ``rate`` the rows giving the channel's value and rate from the state."""

    A: np.ndarray
    C: np.ndarray
    K: np.ndarray
    value: np.ndarray
    rate: np.ndarray


STATES = 4       # per mode: p, v, u, u'
# the cascade's half-power bandwidth is this fraction of one resonator's 2 zeta w
CASCADE_BANDWIDTH = float(np.sqrt(np.sqrt(2.0) - 1.0))


def resonator(w, z):
    return np.array([[0.0, 1.0], [-w * w, -2.0 * z * w]])


def continuous_matrices(modes):
    """(F, G) of the modes' state-space model, state [p_1, v_1, u_1, u_1', p_2, ...]."""
    m = modes.omega.size
    F, G = np.zeros((STATES * m, STATES * m)), np.zeros((STATES * m, m))
    for i, (w, z, var) in enumerate(zip(modes.omega, modes.zeta, modes.variance)):
        f = np.zeros((STATES, STATES))
        f[:2, :2], f[2:, 2:] = resonator(w, z), resonator(w, z)
        f[1, 2] = 1.0
        g = np.array([0.0, 0.0, 0.0, 1.0])
        unit = linalg.solve_continuous_lyapunov(f, -np.outer(g, g))[0, 0]   # var(p) for q = 1
        b = slice(STATES * i, STATES * (i + 1))
        F[b, b], G[b, i] = f, g * np.sqrt(var / unit)
    return F, G


def van_loan(F, G, dt):
    """(A, Q) of the sampled system."""
    n = F.shape[0]
    M = np.zeros((2 * n, 2 * n))
    M[:n, :n], M[:n, n:], M[n:, n:] = -F, G @ G.T, F.T
    E = linalg.expm(M * dt)
    A = E[n:, n:].T
    Q = A @ E[:n, n:]
    return A, 0.5 * (Q + Q.T)


def measurement_rows(modes, channels):
    """C for the measured ``channels`` (a subset of "value", "rate", "acceleration", in order)."""
    m, one, zero = modes.omega.size, np.ones_like(modes.omega), np.zeros_like(modes.omega)
    rows = {"value": np.tile([1.0, 0.0, 0.0, 0.0], m), "rate": np.tile([0.0, 1.0, 0.0, 0.0], m),
            "acceleration": np.ravel(np.column_stack([-modes.omega**2, -2.0 * modes.zeta * modes.omega,
                                                      one, zero]))}
    return np.vstack([rows[c] for c in channels])


def sampled_oscillators(modes, dt, channels, noise_var):
    """The :class:`SampledOscillators` of ``modes`` measured on ``channels`` with white
    noise of the given variances (one per channel)."""
    F, G = continuous_matrices(modes)
    A, Q = van_loan(F, G, dt)
    C = measurement_rows(modes, channels)
    R = np.diag(noise_var)
    P = linalg.solve_discrete_are(A.T, C.T, Q, R)
    K = linalg.solve(C @ P @ C.T + R, C @ P, assume_a="pos").T
    rows = measurement_rows(modes, ("value", "rate"))
    return SampledOscillators(A, C, K, rows[0], rows[1])
