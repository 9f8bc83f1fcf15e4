"""Pseudo-harmonic drive function, eq. (10.38.2) with the decision vector (10.39.2).

    phi(t) = A_0 + sum_{i=1..s} A_i sin(omega_i t + alpha_i)

Parameters are ordered as in (10.39.2): X = [A_0, A_1, omega_1, alpha_1, ..., A_s, omega_s, alpha_s].
Works on numbers, numpy arrays and CasADi symbols.
"""
import casadi as ca
import numpy as np


class PseudoHarmonic:
    """Sum of s sines with free amplitudes, frequencies and phases."""

    def __init__(self, harmonics):
        if int(harmonics) < 1:
            raise ValueError("a pseudo-harmonic drive needs at least one harmonic")
        self.harmonics = int(harmonics)

    @property
    def n_params(self):
        return 1 + 3 * self.harmonics

    def split(self, X):
        """(A_0, [(A_i, omega_i, alpha_i), ...]) from the decision vector."""
        return X[0], [(X[1 + 3 * i], X[2 + 3 * i], X[3 + 3 * i]) for i in range(self.harmonics)]

    def evaluate(self, X, t, derivative=0):
        """d^k phi / dt^k at t; the k-th derivative of A sin(w t + a) is A w^k sin(w t + a + k pi/2)."""
        symbolic = isinstance(X, (ca.SX, ca.MX)) or isinstance(t, (ca.SX, ca.MX))
        sin = ca.sin if symbolic else np.sin
        if not symbolic:
            X = np.asarray(X, dtype=float)
            t = np.asarray(t, dtype=float)
        A0, terms = self.split(X)
        value = A0 if derivative == 0 else 0.0 * A0
        for A, w, alpha in terms:
            value = value + A * w**derivative * sin(w * t + alpha + derivative * np.pi / 2)
        return value
