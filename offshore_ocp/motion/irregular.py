"""Irregular seas and the vessel motion they cause, as a :class:`VesselMotion`.

The long-crested (or, with ``spreading_s``, short-crested) sea is a sum of N wave
components drawn from a JONSWAP spectrum (DNV-RP-C205 3.5.5; :mod:`.spectrum`):

    zeta(t) = sum_j a_j cos(w_j t + e_j)                (wave elevation at the vessel origin)
    DOF_i(t) = sum_j a_j |RAO_i(w_j, beta_j)| cos(w_j t + arg RAO_i(w_j, beta_j) + e_j)

(the superposition of Fossen's MSS ``waveMotionRAO``, zero forward speed, so the encounter
frequency is w). Each DOF is a :class:`HarmonicSeries` in sine form, cos(x) = sin(x + pi/2),
so the motion is a plain :class:`VesselMotion` that every device evaluates symbolically
(CasADi SX/MX) or numerically, with exact time derivatives (sums of sines).

Frequency discretisation (``discretisation``):

- ``"perturbed"`` (default): the range [w_lo, w_hi] is cut into N equal cells of width dw
  and each component's frequency is drawn uniformly inside its cell; its amplitude carries
  the cell's energy, a_j = sqrt(2 int_cell S dw) (= sqrt(2 S(w_j) dw) to first order), so
  the discretised m0 is the spectrum's integral over the range for every draw.
  The frequencies are incommensurate, so the record does not repeat after 2 pi / dw as an
  equally spaced sum would, and resolution is even across the range (RAO peaks in the
  tails are sampled as densely as the spectral peak).
- ``"equal_energy"``: N cells of equal spectral energy, frequency drawn uniformly in
  energy inside each cell, a_j = sqrt(2 m0 / N) for all j.

The default range is [0.5 w_p, 4 w_p] (w_p = 2 pi / Tp): it holds all but 0.2-0.5 % of m0.
Random phases e_j ~ U[0, 2 pi) come from ``numpy.random.default_rng(seed)``; the same
arguments and seed give the same motion. With ``spreading_s`` every component gets its own
direction beta_j = heading + theta_j, theta_j from the cos-2s distribution by stratified
inverse-CDF sampling (one direction per frequency: N components in all, the energy of
every frequency preserved).

Frames: ``frame="project"`` (default; x aft, y starboard, z up, ``docs/design.md``) or
``"mss"`` (x forward, y starboard, z down). The heading is relative to the vessel in the
MSS convention: the direction the waves travel, from the bow towards starboard; 0 following
sea, 90 waves travelling to starboard, 180 head sea. In the project frame the waves travel
along (-cos beta, sin beta, 0). The motion is that of the RAO table's reference point (the
ship-fixed origin); ship-fixed points are taken relative to it.
"""
import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import cumulative_trapezoid
from scipy.integrate import trapezoid as _trapezoid

from . import spectrum as _sp
from .harmonic import DOF_NAMES, HarmonicSeries, VesselMotion, wrap_phase
from .rao import RaoTable, load_rao

GRAVITY = 9.81
DISCRETISATIONS = ("perturbed", "equal_energy")
DEFAULT_RANGE_FACTORS = (0.5, 4.0)


@dataclass(frozen=True, eq=False)
class WaveComponents:
    """The discretised sea: zeta = sum a cos(omega t + phase); arrays of length N."""

    omega: np.ndarray          # rad/s, ascending
    amplitude: np.ndarray      # m
    phase: np.ndarray          # rad, the random phases e_j
    heading_deg: np.ndarray    # relative wave heading of each component (MSS convention)
    domega: np.ndarray         # rad/s, width of the cell each component stands for
    density: np.ndarray        # m^2 s/rad, mean S over that cell: a^2 / 2 = density * domega

    @property
    def m0(self):
        """Variance of the discretised elevation, sum a^2 / 2 (m^2)."""
        return float(np.sum(self.amplitude**2) / 2.0)

    @property
    def hs(self):
        """4 sqrt(m0) of the discretised sea (m)."""
        return 4.0 * math.sqrt(self.m0)

    def __len__(self):
        return int(self.omega.size)


def _rng(seed):
    if isinstance(seed, np.random.Generator):
        return seed
    return np.random.default_rng(seed)


def default_omega_range(tp):
    """(0.5 w_p, 4 w_p), rad/s."""
    wp = _sp.peak_frequency(tp)
    return DEFAULT_RANGE_FACTORS[0] * wp, DEFAULT_RANGE_FACTORS[1] * wp


def wave_components(hs, tp, seed, n_components=200, gamma=None, heading_deg=180.0,
                    spreading_s=None, omega_range=None, discretisation="perturbed"):
    """Draw the N components of a JONSWAP sea (see the module notes)."""
    _sp._check_sea(hs, tp)
    gamma = _sp._resolve_gamma(hs, tp, gamma)
    n = int(n_components)
    if n < 1 or n != n_components:
        raise ValueError(f"n_components must be a positive integer, not {n_components!r}")
    if discretisation not in DISCRETISATIONS:
        raise ValueError(f"discretisation must be one of {DISCRETISATIONS}, not {discretisation!r}")
    lo, hi = default_omega_range(tp) if omega_range is None else map(float, omega_range)
    if not (0 < lo < hi and np.isfinite(hi)):
        raise ValueError(f"omega_range must be (low, high) with 0 < low < high, not {omega_range!r}")
    rng = _rng(seed)
    phase = rng.uniform(0.0, 2.0 * math.pi, n)
    u = rng.uniform(0.0, 1.0, n)
    if discretisation == "perturbed":
        dw = (hi - lo) / n
        omega = lo + (np.arange(n) + u) * dw
        # energy of every cell by Simpson's rule on 16 sub-intervals: the discretised m0
        # is the spectrum's integral over the range wherever the frequency falls in its cell
        sub = 16
        grid = np.linspace(lo, hi, n * sub + 1)
        f = np.asarray(_sp.jonswap(grid, hs, tp, gamma)).reshape(-1)
        weights = np.ones(sub + 1)
        weights[1:-1:2], weights[2:-1:2] = 4.0, 2.0
        cells = f[np.arange(n)[:, None] * sub + np.arange(sub + 1)[None, :]]
        energy = cells @ weights * (dw / sub) / 3.0
        domega = np.full(n, dw)
        density = energy / dw
        amplitude = np.sqrt(2.0 * energy)
    else:
        grid = np.linspace(lo, hi, 20 * n + 1)
        cum = cumulative_trapezoid(_sp.jonswap(grid, hs, tp, gamma), grid, initial=0.0)
        m0 = cum[-1]
        keep = np.concatenate([[True], np.diff(cum) > 0])
        edges = np.interp(np.arange(n + 1) / n * m0, cum[keep], grid[keep])
        omega = np.interp((np.arange(n) + u) / n * m0, cum[keep], grid[keep])
        domega = np.diff(edges)
        density = (m0 / n) / domega
        amplitude = np.full(n, math.sqrt(2.0 * m0 / n))
    if spreading_s is not None:
        q = (rng.permutation(n) + rng.uniform(0.0, 1.0, n)) / n
        theta = _sp.cos2s_quantile(q, float(spreading_s))
        headings = np.mod(heading_deg + np.degrees(theta), 360.0)
    else:
        headings = np.full(n, float(heading_deg) % 360.0)
    return WaveComponents(omega, amplitude, phase, headings, domega, density)


def _series(amplitude, omega, phase_cos, min_amplitude=0.0):
    """HarmonicSeries of sum a cos(omega t + phase_cos), components with a <= min dropped."""
    keep = amplitude > min_amplitude
    return HarmonicSeries(0.0, tuple(float(a) for a in amplitude[keep]),
                          tuple(float(w) for w in omega[keep]),
                          tuple(float(p) for p in wrap_phase(phase_cos[keep] + 0.5 * math.pi)))


@dataclass(frozen=True, eq=False)
class IrregularSea:
    """A drawn sea state with its vessel motion; build it with :func:`irregular_sea`."""

    hs: float
    tp: float
    gamma: float
    heading_deg: float
    spreading_s: object
    frame: str
    omega_range: tuple             # rad/s, the range the components were drawn from
    components: WaveComponents
    rao: RaoTable
    rao_values: np.ndarray         # (6, N) complex RAOs at (omega_j, heading_j), in `frame`
    motion: VesselMotion           # the 6-DOF motion of the ship-fixed origin
    elevation: HarmonicSeries      # wave elevation at the vessel origin

    def dof_std(self, dof):
        """Standard deviation of one DOF from the components, sqrt(sum |RAO|^2 a^2 / 2)."""
        h = self.rao_values[DOF_NAMES.index(dof)]
        return float(np.sqrt(np.sum(np.abs(h) ** 2 * self.components.amplitude**2) / 2.0))

    def dof_std_continuous(self, dof, points=4001):
        """The same from the continuous spectrum (see :func:`response_std`)."""
        return response_std(dof, self.hs, self.tp, self.heading_deg, self.gamma,
                            self.spreading_s, self.rao, self.frame, self.omega_range,
                            points=points)

    def elevation_at(self, t, x=0.0, y=0.0):
        """Wave elevation (m) at the horizontal point (x, y) of ``frame`` fixed at the mean
        vessel position, deep water (k = w^2 / g); numeric t."""
        c = self.components
        beta = np.radians(c.heading_deg)
        dx = -np.cos(beta) if self.frame == "project" else np.cos(beta)
        k = c.omega**2 / GRAVITY
        phase = c.phase - k * (x * dx + y * np.sin(beta))
        return _sum_harmonics(c.amplitude, c.omega, wrap_phase(phase + 0.5 * math.pi), t)


def irregular_sea(hs, tp, heading_deg, seed, n_components=200, gamma=None, spreading_s=None,
                  rao=None, omega_range=None, discretisation="perturbed", frame="project",
                  min_amplitude=0.0):
    """Draw a JONSWAP sea and build the vessel's 6-DOF response (see the module notes).

    hs (m), tp (s), heading_deg (MSS convention, 180 head sea), seed (int or numpy
    Generator), gamma (None: DNV Tp/sqrt(Hs) rule), spreading_s (None: long-crested;
    else the cos-2s exponent), rao (None: shipped supply vessel; a CSV path; or a
    :class:`RaoTable`), omega_range (rad/s; None: (0.5, 4) w_p), min_amplitude (m or rad:
    a DOF keeps only components with a larger amplitude; 0 drops only exact zeros, i.e.
    components above the RAO table).
    """
    table = load_rao(rao)
    gamma = _sp._resolve_gamma(hs, tp, gamma)
    comps = wave_components(hs, tp, seed, n_components, gamma, heading_deg, spreading_s,
                            omega_range, discretisation)
    h = table(comps.omega, comps.heading_deg, frame)
    dofs = {}
    for i, name in enumerate(DOF_NAMES):
        dofs[name] = _series(comps.amplitude * np.abs(h[i]), comps.omega,
                             np.angle(h[i]) + comps.phase, min_amplitude)
    elevation = _series(comps.amplitude, comps.omega, comps.phase)
    rng = default_omega_range(tp) if omega_range is None else tuple(map(float, omega_range))
    return IrregularSea(float(hs), float(tp), gamma, float(heading_deg), spreading_s, frame,
                        rng, comps, table, h, VesselMotion(**dofs), elevation)


def irregular_vessel_motion(hs, tp, heading_deg, seed, n_components=200, gamma=None,
                            spreading_s=None, rao=None, omega_range=None, **kwargs):
    """The :class:`VesselMotion` of :func:`irregular_sea` (project frame by default)."""
    return irregular_sea(hs, tp, heading_deg, seed, n_components, gamma, spreading_s, rao,
                         omega_range, **kwargs).motion


def response_std(dof, hs, tp, heading_deg, gamma=None, spreading_s=None, rao=None,
                 frame="project", omega_range=None, points=4001):
    """sqrt(int int |RAO(w, beta + theta)|^2 S(w) D(theta) dtheta dw), the continuous
    spectral standard deviation of one DOF; ``dof="elevation"`` gives sqrt(m0)."""
    gamma = _sp._resolve_gamma(hs, tp, gamma)
    lo, hi = default_omega_range(tp) if omega_range is None else omega_range
    w = np.linspace(lo, hi, points)
    s = np.asarray(_sp.jonswap(w, hs, tp, gamma))
    if dof == "elevation":
        return float(math.sqrt(_trapezoid(s, w)))
    table = load_rao(rao)
    i = DOF_NAMES.index(dof)
    th, weights = _sp.spreading_directions(spreading_s)
    h2 = sum(weight * np.abs(table(w, heading_deg + math.degrees(angle), frame)[i]) ** 2
             for angle, weight in zip(th, weights))
    return float(math.sqrt(_trapezoid(h2 * s, w)))


# ----------------------------------------------------------------- numeric kinematics
def differentiate(series, order=1):
    """The exact ``order``-th time derivative of a :class:`HarmonicSeries`, as one."""
    if order < 0 or int(order) != order:
        raise ValueError("order must be a non-negative integer")
    if order == 0:
        return series
    a = np.asarray(series.amplitudes, dtype=float)
    w = np.asarray(series.omegas, dtype=float)
    p = np.asarray(series.phases, dtype=float)
    return HarmonicSeries(0.0, tuple(float(x) for x in a * w**order), series.omegas,
                          tuple(float(x) for x in wrap_phase(p + order * 0.5 * math.pi)))


def _sum_harmonics(amplitude, omega, phase, t):
    """sum_j a_j sin(w_j t + p_j) on a numeric time array."""
    t = np.asarray(t, dtype=float)
    out = np.zeros(t.shape)
    for a, w, p in zip(np.asarray(amplitude, float), np.asarray(omega, float), np.asarray(phase, float)):
        out += a * np.sin(w * t + p)
    return out


def series_values(series, t, order=0):
    """Numeric value (order 0) or exact time derivative of a series on a time array."""
    d = differentiate(series, order)
    return d.offset + _sum_harmonics(d.amplitudes, d.omegas, d.phases, t)


def dof_kinematics(motion, t):
    """(q, q_dot, q_ddot), each of shape (6, len(t)): DOF values and their exact time
    derivatives (translations, Euler angles and Euler-angle rates)."""
    t = np.atleast_1d(np.asarray(t, dtype=float))
    out = np.zeros((3, 6, t.size))
    for i, name in enumerate(DOF_NAMES):
        for order in range(3):
            out[order, i] = series_values(getattr(motion, name), t, order)
    return out[0], out[1], out[2]


_K = [np.array([[0, 0, 0], [0, 0, -1], [0, 1, 0]], float),    # skew(e_x)
      np.array([[0, 0, 1], [0, 0, 0], [-1, 0, 0]], float),    # skew(e_y)
      np.array([[0, -1, 0], [1, 0, 0], [0, 0, 0]], float)]    # skew(e_z)


def _elementary(axis, angle):
    """Rotation exp(angle K_axis), shape (n, 3, 3)."""
    c, s = np.cos(angle), np.sin(angle)
    k = _K[axis]
    eye = np.eye(3)
    return eye + s[:, None, None] * k + (1 - c)[:, None, None] * (k @ k)


def point_kinematics(motion, t, ship_point):
    """Inertial position, velocity and acceleration of a ship-fixed point on a time grid.

    r = p + R r', v = p' + R' r', a = p'' + R'' r' with R = Rz(yaw) Ry(pitch) Rx(roll)
    of (10.41) and its derivatives exact from the series (R' r' = R (omega_b x r')).
    Returns three arrays of shape (len(t), 3).
    """
    q, qd, qdd = dof_kinematics(motion, t)
    rp = np.asarray(ship_point, dtype=float).reshape(3)
    mats, d1, d2 = [], [], []
    for axis, i in ((2, 5), (1, 4), (0, 3)):                 # Z, Y, X
        m = _elementary(axis, q[i])
        mk = m @ _K[axis]
        mats.append(m)
        d1.append(qd[i][:, None, None] * mk)
        d2.append(qdd[i][:, None, None] * mk + (qd[i] ** 2)[:, None, None] * (mk @ _K[axis]))
    z, y, x = mats
    dz, dy, dx = d1
    ddz, ddy, ddx = d2
    rot = z @ y @ x
    rot_d = dz @ y @ x + z @ dy @ x + z @ y @ dx
    rot_dd = (ddz @ y @ x + z @ ddy @ x + z @ y @ ddx
              + 2.0 * (dz @ dy @ x + dz @ y @ dx + z @ dy @ dx))
    r = q[:3].T + rot @ rp
    v = qd[:3].T + rot_d @ rp
    a = qdd[:3].T + rot_dd @ rp
    return r, v, a
