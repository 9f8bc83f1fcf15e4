"""Constrained Newmark integration of M q'' + C q' + K q = f(t, q, q') + D R, with D^T q = 0.

The constraint equations are used in the acceleration form (10.36), D^T q'' = W, and each
step solves the system (10.5)

    [ S    -D ] [ a_{n+1} ]   [ f_{n+1} - C v* - K q* ]
    [ c D^T 0 ] [ R_{n+1} ] = [ w_{n+1}               ]

with the average-acceleration Newmark rule (trapezoidal; unconditionally stable, second
order, no numerical damping): q_{n+1} = q* + h^2/4 a_{n+1}, v_{n+1} = v* + h/2 a_{n+1},
q* = q_n + h v_n + h^2/4 a_n, v* = v_n + h/2 a_n, and S = M + h/2 C + h^2/4 K.
M, C, K, D are constant, so the matrix is factorised once. The nonlinear force f (rope,
load) is met by fixed-point iteration on a_{n+1}; optional constant approximations
K_f ~ -df/dq and C_f ~ -df/dv (say a rope's stiffness along its line) turn it into a
quasi-Newton iteration: they enter S and are added back on the right-hand side, so they
change the convergence rate, never the converged step.

Drift control of the constraints (linear, D^T q = 0):
- ``"none"``: D^T a = 0, the bare acceleration form; position and velocity errors may drift.
- ``"baumgarte"``: D^T (a + 2 alpha v + alpha^2 q) = 0 at t_{n+1} (critically damped).
- ``"projection"``: D^T q_{n+1} = 0 exactly (the position-level constraint through the
  Newmark update).
"""
import numpy as np
import scipy.linalg as sla

DRIFT_CONTROLS = ("projection", "baumgarte", "none")


def newmark_predictor(q, v, a, h):
    """The average-acceleration rule's known part of a step of length h from (q, v, a):
    q* = q + h v + h^2/4 a, v* = v + h/2 a."""
    return q + h * v + h * h / 4 * a, v + h / 2 * a


def newmark_update(q_pred, v_pred, a_next, h):
    """The step's end from its predictor and the new acceleration:
    q_{n+1} = q* + h^2/4 a_{n+1}, v_{n+1} = v* + h/2 a_{n+1} (numbers or CasADi symbols)."""
    return q_pred + h * h / 4 * a_next, v_pred + h / 2 * a_next


class ConstrainedNewmark:
    """Factorised constrained Newmark stepper for constant M, C, K, D."""

    def __init__(self, M, C, K, D, h, drift_control="projection", baumgarte_rate=20.0,
                 force_stiffness=None, force_damping=None):
        if drift_control not in DRIFT_CONTROLS:
            raise ValueError(f"drift_control {drift_control!r}: expected one of {DRIFT_CONTROLS}")
        self.M, self.C, self.K, self.D = (np.asarray(A, dtype=float) for A in (M, C, K, D))
        self.h = float(h)
        self.drift_control = drift_control
        self.alpha = float(baumgarte_rate)
        n, m = self.D.shape
        h = self.h
        S = self.M + h / 2 * self.C + h**2 / 4 * self.K
        J = np.zeros_like(S)
        if force_stiffness is not None:
            J += h**2 / 4 * np.asarray(force_stiffness, dtype=float)
        if force_damping is not None:
            J += h / 2 * np.asarray(force_damping, dtype=float)
        self._force_jacobian = J if np.any(J) else None
        S = S + J
        if drift_control == "none":
            self.c = 1.0
        elif drift_control == "baumgarte":
            self.c = 1.0 + self.alpha * h + self.alpha**2 * h**2 / 4
        else:
            self.c = h**2 / 4
        kkt = np.block([[S, -self.D], [self.c * self.D.T, np.zeros((m, m))]])
        self._lu = sla.lu_factor(kkt)
        self.n, self.m = n, m

    def constraint_rhs(self, q_pred, v_pred):
        Dt = self.D.T
        if self.drift_control == "none":
            return np.zeros(self.m)
        if self.drift_control == "baumgarte":
            return -(2 * self.alpha * Dt @ v_pred + self.alpha**2 * Dt @ q_pred)
        return -Dt @ q_pred

    def initial_acceleration(self, t, q, v, force):
        """Consistent a_0 and R_0 from (10.5) with D^T a_0 = 0 (rest relative to the constraints)."""
        m = self.m
        kkt = np.block([[self.M, -self.D], [self.D.T, np.zeros((m, m))]])
        rhs = np.concatenate([force(t, q, v) - self.C @ v - self.K @ q, np.zeros(m)])
        sol = np.linalg.solve(kkt, rhs)
        return sol[: self.n], sol[self.n:]

    def step(self, t_next, q, v, a, force, tol=1e-9, max_iter=20):
        """One step: returns q, v, a, R at t_next and the fixed-point iterations used."""
        h = self.h
        q_pred, v_pred = newmark_predictor(q, v, a, h)
        base = -self.C @ v_pred - self.K @ q_pred
        w = self.constraint_rhs(q_pred, v_pred)
        a_new = a
        scale = max(1.0, np.abs(a).max())
        for it in range(1, max_iter + 1):  # noqa: B007 -- the count is read after the loop
            q_new, v_new = newmark_update(q_pred, v_pred, a_new, h)
            rhs = force(t_next, q_new, v_new) + base
            if self._force_jacobian is not None:
                rhs = rhs + self._force_jacobian @ a_new
            sol = sla.lu_solve(self._lu, np.concatenate([rhs, w]))
            change = np.abs(sol[: self.n] - a_new).max()
            a_new = sol[: self.n]
            if change <= tol * scale:
                break
        q_new, v_new = newmark_update(q_pred, v_pred, a_new, h)
        return q_new, v_new, a_new, sol[self.n:], it
