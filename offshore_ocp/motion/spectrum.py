"""Wave spectra after DNV-RP-C205 (Environmental conditions and environmental loads), 3.5.

One-sided spectra S(w) in m^2 s/rad of the angular frequency w (rad/s), set by the
significant wave height Hs (m) and the peak period Tp (s), w_p = 2 pi / Tp:

- Pierson-Moskowitz (3.5.5.1): S_PM(w) = 5/16 Hs^2 w_p^4 w^-5 exp(-5/4 (w/w_p)^-4);
- JONSWAP (3.5.5.2): S_J(w) = A_gamma S_PM(w) gamma^exp(-0.5 ((w - w_p)/(sigma w_p))^2),
  A_gamma = 1 - 0.287 ln(gamma), sigma = 0.07 for w <= w_p and 0.09 above;
- the peak-shape parameter from Tp/sqrt(Hs) when it is not given (3.5.5.5): gamma = 5 for
  Tp/sqrt(Hs) <= 3.6, exp(5.75 - 1.15 Tp/sqrt(Hs)) between, 1 for >= 5 (Tp in s, Hs in m);
- spectral moments m_n = int w^n S(w) dw, Hs = 4 sqrt(m0), Tz = 2 pi sqrt(m0/m2),
  T1 = 2 pi m0/m1 (3.5.3);
- directional spreading: the cos-2s form (Longuet-Higgins et al. 1963, Mitsuyasu et al.
  1975), normalised on (-pi, pi]:
  D(theta) = Gamma(s + 1) / (2 sqrt(pi) Gamma(s + 1/2)) cos^(2s)(theta / 2);
  DNV-RP-C205 3.5.8 writes the related cos-n form, cos^n(theta) on |theta| <= pi/2.

A_gamma is DNV's approximate normalisation: 4 sqrt(m0) is Hs within 0.2 % for
1 <= gamma <= 5 and within 0.9 % at gamma = 7, the upper end accepted here.
"""
import math

import numpy as np
from scipy import integrate
from scipy.special import gammaln

GAMMA_RANGE = (1.0, 7.0)


def _check_sea(hs, tp):
    if not (np.isfinite(hs) and hs > 0):
        raise ValueError(f"hs must be a positive number of metres, not {hs!r}")
    if not (np.isfinite(tp) and tp > 0):
        raise ValueError(f"tp must be a positive number of seconds, not {tp!r}")


def peak_frequency(tp):
    """w_p = 2 pi / Tp, rad/s."""
    return 2.0 * math.pi / tp


def jonswap_gamma(hs, tp):
    """Peak-shape parameter from the DNV-RP-C205 (3.5.5.5) rule on Tp/sqrt(Hs)."""
    _check_sea(hs, tp)
    r = tp / math.sqrt(hs)
    if r <= 3.6:
        return 5.0
    if r >= 5.0:
        return 1.0
    return math.exp(5.75 - 1.15 * r)


def _resolve_gamma(hs, tp, gamma):
    if gamma is None:
        return jonswap_gamma(hs, tp)
    gamma = float(gamma)
    if not (GAMMA_RANGE[0] <= gamma <= GAMMA_RANGE[1]):
        raise ValueError(f"gamma must lie in [{GAMMA_RANGE[0]:g}, {GAMMA_RANGE[1]:g}], not {gamma:g}")
    return gamma


def pierson_moskowitz(omega, hs, tp):
    """Pierson-Moskowitz spectrum S_PM(w), m^2 s/rad; 0 at w <= 0."""
    _check_sea(hs, tp)
    w = np.asarray(omega, dtype=float)
    wp = peak_frequency(tp)
    out = np.zeros_like(w)
    pos = w > 0
    x = wp / w[pos]
    out[pos] = 5.0 / 16.0 * hs**2 * wp**4 * w[pos] ** -5 * np.exp(-1.25 * x**4)
    return out if out.ndim else float(out)


def jonswap(omega, hs, tp, gamma=None):
    """JONSWAP spectrum S_J(w), m^2 s/rad; ``gamma=None`` takes the DNV Tp/sqrt(Hs) rule.

    gamma = 1 is the Pierson-Moskowitz spectrum.
    """
    gamma = _resolve_gamma(hs, tp, gamma)
    w = np.asarray(omega, dtype=float)
    wp = peak_frequency(tp)
    s_pm = np.asarray(pierson_moskowitz(w, hs, tp))
    sigma = np.where(w <= wp, 0.07, 0.09)
    peak = gamma ** np.exp(-0.5 * ((w - wp) / (sigma * wp)) ** 2)
    out = (1.0 - 0.287 * math.log(gamma)) * s_pm * peak
    return out if out.ndim else float(out)


def spectral_moment(n, omega, density, domega):
    """Discrete moment sum_j w_j^n S_j dw_j of a discretised spectrum."""
    w = np.asarray(omega, dtype=float)
    return float(np.sum(w**n * np.asarray(density, dtype=float) * np.asarray(domega, dtype=float)))


def jonswap_moment(n, hs, tp, gamma=None, omega_min=0.0, omega_max=np.inf):
    """Continuous moment m_n = int_{omega_min}^{omega_max} w^n S_J(w) dw (adaptive quadrature).

    Defined for n < 4 over an infinite upper limit (S ~ w^-5).
    """
    gamma = _resolve_gamma(hs, tp, gamma)
    wp = peak_frequency(tp)
    f = lambda w: w**n * jonswap(w, hs, tp, gamma)
    # split at the peak and in the tail so the quadrature sees the narrow peak
    cuts = [omega_min, 0.2 * wp, 0.8 * wp, wp, 1.3 * wp, 3.0 * wp, 10.0 * wp, omega_max]
    cuts = sorted({c for c in cuts if omega_min <= c <= omega_max})
    total = 0.0
    for a, b in zip(cuts[:-1], cuts[1:]):
        if b > a:
            total += integrate.quad(f, a, b, limit=200, epsabs=0.0, epsrel=1e-10)[0]
    return total


def significant_wave_height(m0):
    """Hs = 4 sqrt(m0)."""
    return 4.0 * math.sqrt(m0)


def zero_upcrossing_period(m0, m2):
    """Tz = 2 pi sqrt(m0 / m2)."""
    return 2.0 * math.pi * math.sqrt(m0 / m2)


def mean_period(m0, m1):
    """T1 = 2 pi m0 / m1."""
    return 2.0 * math.pi * m0 / m1


def cos2s_spreading(theta, s):
    """cos-2s spreading D(theta), 1/rad, theta relative to the mean direction (rad).

    Normalised so that int_{-pi}^{pi} D dtheta = 1; periodic in theta.
    """
    if not (np.isfinite(s) and s > 0):
        raise ValueError(f"the spreading exponent s must be positive, not {s!r}")
    th = np.asarray(theta, dtype=float)
    c = math.exp(gammaln(s + 1.0) - gammaln(s + 0.5)) / (2.0 * math.sqrt(math.pi))
    out = c * np.abs(np.cos(0.5 * np.angle(np.exp(1j * th)))) ** (2.0 * s)
    return out if out.ndim else float(out)


#: directions the cos-2s spreading is integrated over, -pi to pi (2 degrees apart)
SPREADING_DIRECTIONS = 181


def spreading_directions(s, points=SPREADING_DIRECTIONS):
    """The quadrature of a spreading: (relative directions theta (rad), weights summing to 1),
    so that int f(theta) D(theta) dtheta ~ sum_k weights_k f(theta_k). ``s`` None: a
    long-crested sea, the one direction 0. The trapezoid rule over ``points`` directions from
    -pi to pi, D renormalised on them."""
    if s is None:
        return np.zeros(1), np.ones(1)
    th = np.linspace(-math.pi, math.pi, points)
    step = np.full(points, th[1] - th[0])
    step[[0, -1]] *= 0.5
    w = np.asarray(cos2s_spreading(th, float(s))) * step
    return th, w / w.sum()


def cos2s_quantile(q, s, points=4001):
    """Inverse of the cumulative cos-2s distribution: theta (rad, in [-pi, pi]) for q in [0, 1]."""
    th = np.linspace(-math.pi, math.pi, points)
    cdf = integrate.cumulative_trapezoid(cos2s_spreading(th, s), th, initial=0.0)
    cdf /= cdf[-1]
    keep = np.concatenate([[True], np.diff(cdf) > 0])     # np.interp wants increasing xp
    return np.interp(np.asarray(q, dtype=float), cdf[keep], th[keep])
