"""The vessel's response to a sea, spectrally: motion spectra, significant amplitudes and
zero-crossing periods of the six DOFs and of points on the deck.

A response with transfer function H(w, beta) in a sea of spectrum S(w) and spreading D(theta)
has the spectrum S_r(w) = int |H(w, beta + theta)|^2 D(theta) dtheta S(w) and the moments
m_n = int w^n S_r dw; its significant amplitude is 2 sqrt(m0) (the mean of the highest third
of the amplitudes of a narrow-band Gaussian response, DNV-RP-C205 3.3) and its mean
zero-upcrossing period 2 pi sqrt(m0 / m2). A swell adds its own spectrum (the responses of
independent seas add in variance).

A point r of the deck (project frame: x aft, y starboard, z up, from the vessel origin)
moves by t + theta x r for small angles (the first order of (10.41)'s T_D).
"""
import math
from dataclasses import dataclass, field

import numpy as np

from ..motion import spectrum as sp
from ..motion.harmonic import DOF_NAMES
from ..motion.irregular import default_omega_range
from ..motion.rao import point_rao

AXES = ("x", "y", "z")


@dataclass(frozen=True)
class VesselView:
    """What ``ocp vessel`` shows of a problem file: its RAO table, its sea, the device's points."""

    rao: object                             # RaoTable
    sea: object = None                      # SeaStateConfig or None
    points: dict = field(default_factory=dict)   # name -> (x, y, z), project frame, m


@dataclass(frozen=True)
class SeaPart:
    """One JONSWAP sea of a sea state (the wind sea or its swell)."""

    hs: float
    tp: float
    heading_deg: float
    gamma: float | None
    spreading_s: float | None


def sea_parts(sea):
    """The wind sea and, if any, the swell of a SeaStateConfig (a changing sea: its start)."""
    parts = [SeaPart(sea.hs, sea.tp, sea.heading_deg, sea.gamma, sea.spreading_s)]
    if sea.swell is not None:
        s = sea.swell
        heading = sea.heading_deg if s.heading_deg is None else s.heading_deg
        parts.append(SeaPart(s.hs, s.tp, heading, s.gamma, s.spreading_s))
    return parts


def part_response(view, part, omega):
    """|H|^2 of the DOFs (6, n) and of every point's axes ({name: (3, n)}) in one sea part,
    averaged over its directions."""
    th, weights = sp.spreading_directions(part.spreading_s)
    dofs = np.zeros((6, omega.size))
    points = {name: np.zeros((3, omega.size)) for name in view.points}
    for angle, weight in zip(th, weights):
        h = view.rao(omega, part.heading_deg + math.degrees(angle), "project")
        dofs += weight * np.abs(h) ** 2
        for name, r in view.points.items():
            points[name] += weight * np.abs(point_rao(h, r)) ** 2
    return dofs, points


#: the largest share of a sea's energy (in the range the seas are drawn over, [0.5, 4] w_p) a
#: table may leave out: a significant amplitude is 2 sqrt(m0), so a response misread on 1 % of
#: the energy moves it by about 0.5 % when the response there is of the size of the rest; a
#: larger share can move it by anything (a table that stops at 7.5 s in a Tp 9 s sea holds half
#: of it and halves the heave)
MAX_SHARE_OUTSIDE = 0.01
#: the response at the table's highest frequency, as a share of the table's largest, below
#: which the zero the table gives above it is the short-wave limit (the shipped table: 1.3 %)
SHORT_WAVE_SHARE = 0.05


def band_outside(table, part):
    """(share of the part's energy below the table where the held first column is not the
    long-wave limit, share above it where the table has not fallen off), of the energy in the
    range the seas are drawn over."""
    from ..motion.rao import long_wave_check
    low, high = default_omega_range(part.tp)
    total = sp.jonswap_moment(0, part.hs, part.tp, part.gamma, low, high)
    w0, w1 = float(table.omegas[0]), float(table.omegas[-1])
    below = above = 0.0
    if w0 > low and long_wave_check(table)["heave_z"] != "down":
        below = sp.jonswap_moment(0, part.hs, part.tp, part.gamma, low, min(w0, high)) / total
    peak = np.abs(table.values).max(axis=(1, 2))
    top = np.abs(table.values[:, :, -1]).max(axis=1)
    if w1 < high and np.any(top > SHORT_WAVE_SHARE * np.maximum(peak, 1e-12)):
        above = sp.jonswap_moment(0, part.hs, part.tp, part.gamma, max(w1, low), high) / total
    return below, above


def check_sea_band(table, parts):
    """ValueError naming the share of a sea's energy the table leaves out, when more than
    :data:`MAX_SHARE_OUTSIDE` (below: periods longer than the table's, which does not reach the
    long-wave limit; above: shorter periods, where its response has not fallen off)."""
    for part in parts:
        below, above = band_outside(table, part)
        for share, side, fix in ((below, "longer", "longest"), (above, "shorter", "shortest")):
            if share > MAX_SHARE_OUTSIDE:
                edge = 2.0 * math.pi / float(table.omegas[0] if side == "longer" else table.omegas[-1])
                raise ValueError(f"{table.source}: the table's {fix} period is {edge:.3g} s, and "
                                 f"{100 * share:.1f} % of the energy of the sea Hs {part.hs:g} m, Tp {part.tp:g} s "
                                 f"lies at {side} periods "
                                 f"(more than {100 * MAX_SHARE_OUTSIDE:g} % is refused): extend the table's periods")


def omega_grid(view, points=2001):
    """The frequencies the spectra are integrated over: every part's range, within the table's."""
    ranges = [default_omega_range(p.tp) for p in sea_parts(view.sea)]
    low = min(r[0] for r in ranges)
    high = min(max(r[1] for r in ranges), float(view.rao.omegas[-1]))
    return np.linspace(low, high, points)


def response_spectra(view, omega):
    """(wave spectrum (n,), DOF spectra (6, n), {point: (3, n)}) of the view's sea."""
    wave = np.zeros(omega.size)
    dofs = np.zeros((6, omega.size))
    points = {name: np.zeros((3, omega.size)) for name in view.points}
    for part in sea_parts(view.sea):
        s = np.asarray(sp.jonswap(omega, part.hs, part.tp, part.gamma))
        d, p = part_response(view, part, omega)
        wave += s
        dofs += d * s
        for name in points:
            points[name] += p[name] * s
    return wave, dofs, points


def statistics(spectrum, omega):
    """Significant amplitude 2 sqrt(m0) and zero-upcrossing period 2 pi sqrt(m0 / m2)."""
    m0 = float(np.trapezoid(spectrum, omega))
    m2 = float(np.trapezoid(omega ** 2 * spectrum, omega))
    period = 2.0 * math.pi * math.sqrt(m0 / m2) if m2 > 0 else None
    return {"significant_amplitude": 2.0 * math.sqrt(max(m0, 0.0)), "zero_crossing_period_s": period}


def sea_statistics(view, omega=None):
    """The significant amplitudes and zero-crossing periods of the sea, the DOFs and the points."""
    omega = omega_grid(view) if omega is None else omega
    wave, dofs, points = response_spectra(view, omega)
    return {
        "wave": statistics(wave, omega),
        "dofs": {name: statistics(dofs[i], omega) for i, name in enumerate(DOF_NAMES)},
        "points": {name: {axis: statistics(p[k], omega) for k, axis in enumerate(AXES)}
                   for name, p in points.items()},
    }


def table_summary(table):
    """Per DOF, the largest RAO amplitude of the table with its period and heading."""
    from ..motion.rao import long_wave_check
    values = np.abs(table.tabulated("project"))
    out = {}
    for i, name in enumerate(DOF_NAMES):
        h, k = np.unravel_index(np.argmax(values[i]), values[i].shape)
        out[name] = {"max_amplitude": float(values[i, h, k]),
                     "period_s": float(2.0 * math.pi / table.omegas[k]),
                     "heading_deg": float(table.headings_deg[h])}
    check = long_wave_check(table)
    return {"source": table.source, "headings": int(table.headings_deg.size),
            "frequencies": int(table.omegas.size),
            "omega_range_rad_s": [float(table.omegas[0]), float(table.omegas[-1])],
            "long_wave_heave_z": check["heave_z"], "peaks": out}
