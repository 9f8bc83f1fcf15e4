"""Mixed irregular seas, still sums of sines: a swell on a wind sea, and a sea that changes.

Both results are plain :class:`VesselMotion` of :class:`HarmonicSeries`, so every device
takes them symbolically (CasADi) or numerically with exact derivatives, as any sea.

**Bimodal sea** (wind sea + swell, two JONSWAP peaks, DNV-RP-C205 3.5.7): two independent
seas' motions add, DOF(t) = DOF_wind(t) + DOF_swell(t) (:func:`superpose`: the series
concatenated per DOF, offsets added), so var = var_wind + var_swell.

**Crossfade** (a sea going from A at t = 0 to B at t = T_c, :func:`crossfade`), W = pi / (2 T_c):

    DOF(t) = cos(W t) A(t) + sin(W t) B(t)

A and B independent, the local variance is cos^2(W t) var_A + sin^2(W t) var_B, so
Hs(t)^2 = cos^2(W t) Hs_A^2 + sin^2(W t) Hs_B^2 (energy preserving). The values are A's at
t = 0 and B's at T_c; the rates carry the weights' own, A' + W B at t = 0 and B' - W A at T_c
(a share of order W / w of the motion's rates). Product to sum:

    cos(W t) a sin(w t + p) = a/2 [sin((w + W) t + p) + sin((w - W) t + p)]
    sin(W t) a sin(w t + p) = a/2 [sin((w - W) t + p + pi/2) + sin((w + W) t + p - pi/2)]
    cos(W t) c = c sin(W t + pi/2),    sin(W t) c = c sin(W t)        (the offsets c)

A term of negative frequency w - W < 0 is written with |w - W|, sin(-x + p) = sin(x + pi - p);
one of frequency exactly 0 is a constant and joins the offset. The weights are periodic:
before t = 0 (the MRU history) the mix is still mostly A (cos ~ 1, sin slightly negative),
and past T_c it turns back towards A (-A at 2 T_c), so T_c should be at least the simulated
time (with any look-ahead past it).

Seeds (:func:`derived_seed`): the wind sea and sea A draw from
``numpy.random.default_rng(seed)``; the swell from ``SeedSequence(seed, spawn_key=(1,))`` and
the crossfade's sea B from ``SeedSequence(seed, spawn_key=(2,))`` (``SeedSequence(seed).spawn(3)[1]``
and ``[2]``): independent streams, the same seed gives the same mixed sea.
"""
import math

import numpy as np

from .harmonic import DOF_NAMES, HarmonicSeries, VesselMotion, wrap_phase

SWELL_STREAM = 1
CHANGE_STREAM = 2


def derived_seed(seed, stream):
    """The generator of a sea derived from ``seed``: SeedSequence(seed, spawn_key=(stream,))."""
    return np.random.default_rng(np.random.SeedSequence(int(seed), spawn_key=(int(stream),)))


def crossfade_rate(duration_s):
    """W = pi / (2 T_c), rad/s: the crossfade is A at t = 0 and B at t = T_c."""
    if not (math.isfinite(duration_s) and duration_s > 0):
        raise ValueError(f"duration_s must be a positive number of seconds, not {duration_s!r}")
    return 0.5 * math.pi / float(duration_s)


def add_series(*series):
    """The sum of HarmonicSeries: offsets added, terms concatenated."""
    return HarmonicSeries(float(sum(s.offset for s in series)),
                          tuple(a for s in series for a in s.amplitudes),
                          tuple(w for s in series for w in s.omegas),
                          tuple(p for s in series for p in s.phases))


def superpose(*motions):
    """The VesselMotion of independent seas acting together, DOF by DOF."""
    return VesselMotion(**{d: add_series(*(getattr(m, d) for m in motions)) for d in DOF_NAMES})


def _positive(offset, amplitude, omega, phase):
    """The series of sum a sin(w t + p) + offset with every w > 0: w < 0 flipped, w = 0 a constant."""
    flip = omega < 0
    omega, phase = np.where(flip, -omega, omega), np.where(flip, math.pi - phase, phase)
    still = omega == 0
    offset = float(offset + np.sum(amplitude[still] * np.sin(phase[still])))
    keep = ~still
    return HarmonicSeries(offset, tuple(float(a) for a in amplitude[keep]), tuple(float(w) for w in omega[keep]),
                          tuple(float(p) for p in wrap_phase(phase[keep])))


def modulate(series, rate, weight):
    """``weight(rate t) * series(t)`` as a HarmonicSeries, weight "cos" or "sin" (product to sum)."""
    a = np.asarray(series.amplitudes, dtype=float)
    w = np.asarray(series.omegas, dtype=float)
    p = np.asarray(series.phases, dtype=float)
    if weight == "cos":
        shift_up, shift_down, phase_offset = 0.0, 0.0, 0.5 * math.pi
    elif weight == "sin":
        shift_up, shift_down, phase_offset = -0.5 * math.pi, 0.5 * math.pi, 0.0
    else:
        raise ValueError(f"weight must be 'cos' or 'sin', not {weight!r}")
    amplitude = np.concatenate([a / 2, a / 2, [series.offset]])
    omega = np.concatenate([w + rate, w - rate, [rate]])
    phase = np.concatenate([p + shift_up, p + shift_down, [phase_offset]])
    keep = amplitude != 0
    return _positive(0.0, amplitude[keep], omega[keep], phase[keep])


def crossfade(a, b, duration_s):
    """cos(W t) a(t) + sin(W t) b(t), W = pi / (2 duration_s): VesselMotion a at t = 0, b at
    t = duration_s (see the module notes)."""
    rate = crossfade_rate(duration_s)
    return VesselMotion(**{d: add_series(modulate(getattr(a, d), rate, "cos"), modulate(getattr(b, d), rate, "sin"))
                           for d in DOF_NAMES})
