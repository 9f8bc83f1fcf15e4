"""The oscillators that stand for a measured motion: frequencies, damping and variances
identified from the record's spectrum, and the MRU channel's white-noise level.

The one-sided power spectral density G(f) of a record is Welch's estimate (Hann windows,
half overlap). White noise of variance s^2 sampled at f_s has the flat density
2 s^2 / f_s, so the noise variance is the median of G over the top of the band (the
vessel moves well below half the Nyquist frequency at 10 Hz), times f_s / 2.

The motion's density, G minus that floor, is cut into ``modes`` cells of equal energy over
the band where it exceeds a fraction of its peak; each cell becomes one damped oscillator
at the cell's energy-weighted mean frequency, with the cell's energy as its variance and
its half-power bandwidth equal to the cell's width (``oscillator_model.py``). The sum of the oscillators'
spectra then follows the measured one: the approach of prediction-based heave
compensation with a sum of sinusoids whose frequencies come from the recent motion
spectrum (Kuechler, Mahl, Neupert, Schneider, Sawodny, IEEE/ASME Trans. Mechatronics 16,
2011), with the sinusoids given a bandwidth so that a Kalman filter can track them.
"""
from dataclasses import dataclass

import numpy as np
from scipy import signal

from .oscillator_model import CASCADE_BANDWIDTH

NOISE_BAND = (0.6, 1.0)     # of the Nyquist frequency: where only the MRU's noise is left
SIGNAL_FLOOR = 1e-3         # the band of the modes: density above this fraction of its peak
ZETA_RANGE = (0.005, 0.3)
SEGMENT = 1024              # Welch segment, samples (102.4 s at 10 Hz)


@dataclass(frozen=True)
class Modes:
    """Damped oscillators standing for one channel's motion: w (rad/s), zeta (-) and
    variance (the channel's unit squared) per mode; the record's white-noise variance
    taken off before the modes were cut."""

    omega: np.ndarray
    zeta: np.ndarray
    variance: np.ndarray
    noise_variance: float = 0.0


def density(x, dt):
    """(f in Hz, one-sided Welch density) of a record, its mean removed."""
    x = np.asarray(x, dtype=float)
    return signal.welch(x - x.mean(), fs=1.0 / dt, nperseg=min(SEGMENT, x.size), detrend="constant")


def floor_variance(f, g, dt):
    """The white-noise variance a density (f, g) has at its floor (module notes)."""
    nyquist = 0.5 / dt
    top = (f >= NOISE_BAND[0] * nyquist) & (f <= NOISE_BAND[1] * nyquist)
    return float(np.median(g[top]) * nyquist)


def noise_variance(x, dt):
    """The white-noise variance of a record, from its density's floor."""
    return floor_variance(*density(x, dt), dt)


def identify_modes(x, dt, modes, min_noise=0.0):
    """The :class:`Modes` of a record (module notes), its noise variance estimated from the
    floor and taken at least ``min_noise``."""
    f, g = density(x, dt)
    nyquist = 0.5 / dt
    noise = max(floor_variance(f, g, dt), float(min_noise))
    motion = np.clip(g - noise / nyquist, 0.0, None)
    motion[f >= NOISE_BAND[0] * nyquist] = 0.0
    band = np.flatnonzero(motion >= SIGNAL_FLOOR * motion.max())
    if motion.max() <= 0.0 or band.size == 0:
        raise ValueError("no motion above the noise floor to identify")
    df = f[1] - f[0]
    sel = slice(band[0], band[-1] + 1)
    fb, gb = f[sel], motion[sel] * df
    cum = np.concatenate([[0.0], np.cumsum(gb)])
    edges = np.searchsorted(cum, np.linspace(0.0, cum[-1], modes + 1)[1:-1])
    groups = [grp for grp in np.split(np.arange(fb.size), edges) if grp.size]
    omega, zeta, variance = [], [], []
    for grp in groups:
        e = gb[grp].sum()
        if e <= 0.0:
            continue
        w = 2.0 * np.pi * float((fb[grp] * gb[grp]).sum() / e)
        width = 2.0 * np.pi * df * grp.size
        omega.append(w)
        zeta.append(float(np.clip(width / (2.0 * w * CASCADE_BANDWIDTH), *ZETA_RANGE)))
        variance.append(float(e))
    return Modes(np.array(omega), np.array(zeta), np.array(variance), noise)
