"""Clamped-free (cantilever) modes of a uniform Euler-Bernoulli beam, and the modal
integrals a floating-frame beam model needs.

The beam runs along s in [0, L], clamped at s = 0. Mode i is

    phi_i(s) = cosh(b s) - cos(b s) - sigma_i (sinh(b s) - sin(b s)),
    sigma_i = (cosh(b L) + cos(b L)) / (sinh(b L) + sin(b L)),   b = beta_i,

with beta_i L the i-th root of cos(x) cosh(x) = -1 (1.8751, 4.6941, 7.8548, ...). Here each
mode is scaled so that phi_i(L) = 1: the modal coordinate is the mode's tip deflection.
Natural frequency omega_i = (beta_i L)^2 sqrt(E I / (mu L^4)), mu = rho A the mass per length.

For a point of the beam at r(s) = a0 + s a1 + sum_i phi_i(s) b_i (the floating-frame form of
a transversely deflected beam: a0 the root, a1 the unit tangent, b_i = q_i d_i the modal
deflections along fixed section directions d_i), the beam's kinetic energy, weight and
elastic energy need only the integrals

    int phi_i, int s phi_i, int phi_i phi_j, int phi_i'' phi_j'' over [0, L],

plus phi_i(L) = 1 and the tip slopes phi_i'(L). They are computed by Gauss-Legendre
quadrature of the closed forms (no tables), exact to rounding for the modes used here.
"""
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq


def cantilever_roots(n):
    """The first n roots beta_i L of cos(x) cosh(x) + 1 = 0."""
    f = lambda x: np.cos(x) * np.cosh(x) + 1.0
    roots = []
    for i in range(n):
        # the i-th root lies near (i + 1/2) pi; bracket it on (i pi, (i + 1) pi) for i >= 1
        lo, hi = (1.0, 3.0) if i == 0 else (i * np.pi + 1e-9, (i + 1) * np.pi - 1e-9)
        roots.append(brentq(f, lo, hi, xtol=1e-15, rtol=1e-15, maxiter=200))
    return np.array(roots)


def _shape(x, bl):
    """phi(x), phi'(x), phi''(x) in the unit coordinate x = s / L (derivatives d/dx), unscaled."""
    sigma = (np.cosh(bl) + np.cos(bl)) / (np.sinh(bl) + np.sin(bl))
    z = bl * x
    ch, c, sh, s = np.cosh(z), np.cos(z), np.sinh(z), np.sin(z)
    phi = ch - c - sigma * (sh - s)
    d1 = bl * (sh + s - sigma * (ch - c))
    d2 = bl**2 * (ch + c - sigma * (sh + s))
    return phi, d1, d2


@dataclass(frozen=True)
class CantileverModes:
    """n cantilever modes of a beam of length L, each scaled to a unit tip deflection.

    Arrays (SI units, s in m): ``beta_L`` (n,), ``int_phi`` (n,) = int phi_i ds [m],
    ``int_s_phi`` (n,) = int s phi_i ds [m^2], ``int_phi_phi`` (n, n) = int phi_i phi_j ds [m],
    ``int_curv`` (n, n) = int phi_i'' phi_j'' ds [1/m^3], ``tip_slope`` (n,) = phi_i'(L) [1/m].
    """

    length: float
    beta_L: np.ndarray
    int_phi: np.ndarray
    int_s_phi: np.ndarray
    int_phi_phi: np.ndarray
    int_curv: np.ndarray
    tip_slope: np.ndarray

    @classmethod
    def compute(cls, n, length, quadrature_points=96):
        if n < 1:
            raise ValueError("CantileverModes: need at least one mode")
        L = float(length)
        bl = cantilever_roots(n)
        x, w = np.polynomial.legendre.leggauss(quadrature_points)
        x, w = 0.5 * (x + 1.0), 0.5 * w                      # on [0, 1]
        phi, d2 = np.empty((n, x.size)), np.empty((n, x.size))
        slope = np.empty(n)
        for i, b in enumerate(bl):
            p, _, c2 = _shape(x, b)
            tip, tip_d1, _ = _shape(np.array([1.0]), b)
            phi[i], d2[i] = p / tip[0], c2 / tip[0]
            slope[i] = tip_d1[0] / tip[0] / L
        return cls(L, bl, L * phi @ w, L**2 * (phi * x) @ w, L * (phi * w) @ phi.T,
                   (d2 * w) @ d2.T / L**3, slope)

    @property
    def n(self):
        return len(self.beta_L)

    def shape(self, s):
        """phi_i(s) for an array s (m): (n, len(s))."""
        x = np.atleast_1d(np.asarray(s, float)) / self.length
        out = []
        for b in self.beta_L:
            p, _, _ = _shape(x, b)
            tip, _, _ = _shape(np.array([1.0]), b)
            out.append(p / tip[0])
        return np.array(out)

    def modal_mass(self, mass_per_length):
        """mu int phi_i^2 (kg): the generalised mass of mode i on a fixed base."""
        return mass_per_length * np.diag(self.int_phi_phi).copy()

    def modal_stiffness(self, EI):
        """E I int phi_i''^2 (N/m)."""
        return EI * np.diag(self.int_curv).copy()

    def frequencies(self, EI, mass_per_length):
        """Natural frequencies omega_i (rad/s) of the bare cantilever."""
        return np.sqrt(self.modal_stiffness(EI) / self.modal_mass(mass_per_length))

    def static_tip_deflection(self, EI, tip_force=0.0, distributed=0.0):
        """Tip deflection of the truncated modal model under a transverse tip force (N) and a
        uniform transverse load (N/m): sum_i f_i / k_i with f_i the modal forces."""
        k = self.modal_stiffness(EI)
        f = tip_force * 1.0 + distributed * self.int_phi
        return float(np.sum(f / k))
