"""How a control is parametrised inside the transcription.

Every parametrisation turns a decision vector ``theta`` into, for each shooting interval
k, a small vector ``w_k`` and a *local law* ``u(t_k, tau, w_k)`` giving the control at
local time tau in [0, h]. The transcription only sees (w_k, local law), so it never
knows whether the drive is piecewise constant, a spline or a sum of sines.

- :class:`PiecewiseConstant`: one value per interval (the multiple-shooting default).
- :class:`SplineDrive`: the control is the ``order``-th derivative of a cubic spline
  through nodal values (10.8)-(10.11): a spline of the drum *angle* with the drum
  *acceleration* as control is ``order=2``. The spline's knots lie on the shooting grid,
  so inside an interval the control is an exact polynomial.
- :class:`HarmonicDrive`: the control is the ``order``-th derivative of the pseudo-harmonic
  function (10.38.2).

Spline and harmonic drive functions also give the initial values of the integrator chain they
drive (drum speed and angle at t = 0), and may be *anchored*: the drive's value at t = 0
fixed (the drum angle is measured from its start, so it is 0 there).
"""
import math

import casadi as ca
import numpy as np

from ..drive_functions import CubicSpline, PseudoHarmonic


class PiecewiseConstant:
    """One decision per shooting interval, held over the interval."""

    kind = "piecewise_constant"
    order = 0

    def __init__(self, intervals, guess=0.0, scale=1.0):
        self.intervals = int(intervals)
        self.local_size = 1
        self.guess = float(guess)
        self.scale = float(scale)

    @property
    def n_decisions(self):
        return self.intervals

    def local(self, t0, tau, w):
        return w[0]

    def interval_params(self, theta):
        return ca.reshape(theta, 1, self.intervals)

    def chain_initial(self, theta):
        return []

    def initial_guess(self):
        return np.full(self.n_decisions, self.guess)

    def scales(self):
        return np.full(self.n_decisions, self.scale)

    def bounds(self):
        return np.full(self.n_decisions, -np.inf), np.full(self.n_decisions, np.inf)

    def describe(self):
        return {"kind": self.kind, "intervals": self.intervals}


class SplineDrive:
    """Control = d^order/dt^order of a cubic spline through nodal values on grid knots."""

    kind = "spline"

    def __init__(self, knots, grid, order=0, start="natural", end="natural",
                 anchor=None, scale=1.0):
        self.spline = CubicSpline(knots, start, end)
        self.order = int(order)
        if not 0 <= self.order <= 3:
            raise ValueError("spline drive order must be 0..3")
        grid = np.asarray(grid, dtype=float)
        self.intervals = grid.size - 1
        left, right = grid[:-1], grid[1:]
        inside = self.spline.segment_index(left) == self.spline.segment_index(right - 1e-9 * (right - left))
        if not np.all(inside):
            raise ValueError("spline knots must lie on the shooting grid (knot spacing a multiple "
                             "of the interval length)")
        self.anchor = anchor
        self.scale = float(scale)
        # local law: Taylor polynomial of degree 3 - order at each interval's left end
        self.local_size = 4 - self.order
        rows = [self.spline.basis(left, self.order + j) / math.factorial(j)
                for j in range(self.local_size)]
        self._local_map = np.stack(rows, axis=1)            # N x local_size x n_nodes
        self._chain_map = [self.spline.basis([grid[0]], self.order - 1 - j)[0]
                           for j in range(self.order)]       # rate first, value last

    @property
    def n_decisions(self):
        return self.spline.n_nodes - (self.anchor is not None)

    def nodal_values(self, theta):
        if self.anchor is None:
            return theta
        return ca.vertcat(self.anchor, theta)

    def local(self, t0, tau, w):
        return sum(w[j] * tau**j for j in range(self.local_size))

    def interval_params(self, theta):
        M = self.nodal_values(theta)
        flat = ca.DM(self._local_map.reshape(-1, self.spline.n_nodes))
        return ca.reshape(ca.mtimes(flat, M), self.local_size, self.intervals)

    def chain_initial(self, theta):
        M = self.nodal_values(theta)
        # rows of exact zeros (a clamped start) stay structural zeros, not constraints
        return [ca.mtimes(ca.sparsify(ca.DM(np.where(np.abs(row) > 1e-12 * max(1.0, np.abs(row).max()),
                                                      row, 0.0))).T, M)
                for row in self._chain_map]

    def initial_guess(self):
        return np.zeros(self.n_decisions)

    def scales(self):
        return np.full(self.n_decisions, self.scale)

    def bounds(self):
        return np.full(self.n_decisions, -np.inf), np.full(self.n_decisions, np.inf)

    def describe(self):
        return {"kind": self.kind, "nodes": int(self.spline.n_nodes), "order": self.order,
                "start": self.spline.start, "end": self.spline.end,
                "knots_s": self.spline.knots.tolist()}


class HarmonicDrive:
    """Control = d^order/dt^order of A_0 + sum A_i sin(omega_i t + alpha_i) (10.38.2)."""

    kind = "harmonic"

    def __init__(self, harmonics, intervals, order=0, omegas=None, amplitude_guess=0.1,
                 anchor=None, amplitude_scale=1.0, bounds=None):
        self.harmonic = PseudoHarmonic(harmonics)
        self.order = int(order)
        self.intervals = int(intervals)
        self.anchor = anchor
        self.local_size = self.harmonic.n_params
        omegas = list(omegas or [])
        if not omegas:
            raise ValueError("a harmonic drive needs starting frequencies (the wave frequencies)")
        # start at the wave frequencies, then their multiples (10.60)
        self.omega_guess = [omegas[i] if i < len(omegas) else omegas[0] * (i - len(omegas) + 2)
                            for i in range(harmonics)]
        self.amplitude_guess = float(amplitude_guess)
        self.amplitude_scale = float(amplitude_scale)
        # optional (lo, hi) over the decisions, as in (10.66); replaces the default bounds
        self._bounds = None
        if bounds is not None:
            lo, hi = (np.asarray(b, dtype=float).reshape(-1) for b in bounds)
            if lo.size != self.n_decisions or hi.size != self.n_decisions:
                raise ValueError(f"harmonic drive bounds need {self.n_decisions} values each")
            if np.any(lo > hi):
                raise ValueError("harmonic drive bounds: a lower bound above its upper bound")
            self._bounds = (lo, hi)

    @property
    def n_decisions(self):
        return self.harmonic.n_params - (self.anchor is not None)

    def full_params(self, theta):
        """X of (10.39.2); an anchored drive has A_0 = anchor - sum A_i sin(alpha_i)."""
        if self.anchor is None:
            return theta
        A0 = self.anchor
        for i in range(self.harmonic.harmonics):
            A0 = A0 - theta[3 * i] * ca.sin(theta[3 * i + 2])
        return ca.vertcat(A0, theta)

    def local(self, t0, tau, w):
        return self.harmonic.evaluate(w, t0 + tau, self.order)

    def interval_params(self, theta):
        return ca.repmat(self.full_params(theta), 1, self.intervals)

    def chain_initial(self, theta):
        X = self.full_params(theta)
        return [self.harmonic.evaluate(X, 0.0, self.order - 1 - j) for j in range(self.order)]

    def initial_guess(self):
        guess = []
        for w in self.omega_guess:
            guess += [self.amplitude_guess, w, 0.0]
        return np.array(([0.0] if self.anchor is None else []) + guess)

    def scales(self):
        s = []
        for w in self.omega_guess:
            s += [self.amplitude_scale, 0.05 * w, 0.5]
        return np.array(([self.amplitude_scale] if self.anchor is None else []) + s)

    def bounds(self):
        if self._bounds is not None:
            return self._bounds[0].copy(), self._bounds[1].copy()
        lo, hi = [], []
        for w in self.omega_guess:
            lo += [-np.inf, 0.05 * w, -np.inf]
            hi += [np.inf, 20.0 * w, np.inf]
        if self.anchor is None:
            lo, hi = [-np.inf] + lo, [np.inf] + hi
        return np.array(lo), np.array(hi)

    def describe(self):
        return {"kind": self.kind, "harmonics": self.harmonic.harmonics, "order": self.order}
