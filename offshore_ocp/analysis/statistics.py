"""Amplitude measures of a simulated or optimised time series."""
import math

import numpy as np


def half_peak_to_peak(t, z, horizon):
    """Half the peak-to-peak of z over the second half of the horizon."""
    late = t >= horizon / 2 - 1e-12
    return float((z[late].max() - z[late].min()) / 2)


def significant_amplitude(std):
    """Significant amplitude of a narrow-band Gaussian response, 2 sigma (the mean of the
    highest third of the amplitudes, Rayleigh-distributed)."""
    return 2.0 * float(std)


def most_probable_maximum(std, zero_upcrossing_period_s, duration_s=3 * 3600.0):
    """Most probable largest amplitude in ``duration_s``: sigma sqrt(2 ln N), N the number of
    zero up-crossings (Rayleigh-distributed amplitudes of a narrow-band Gaussian process)."""
    n = duration_s / zero_upcrossing_period_s
    if n <= 1:
        raise ValueError("the duration must hold more than one zero up-crossing period")
    return float(std) * math.sqrt(2.0 * math.log(n))


def zero_upcrossing_period(t, x):
    """Mean zero up-crossing period of x(t) about its mean, from the up-crossings' times
    (linearly interpolated); NaN when x crosses fewer than twice."""
    t, x = np.asarray(t, float), np.asarray(x, float)
    y = x - x.mean()
    up = np.flatnonzero((y[:-1] < 0) & (y[1:] >= 0))
    if up.size < 2:
        return math.nan
    times = t[up] - y[up] * (t[up + 1] - t[up]) / (y[up + 1] - y[up])
    return float((times[-1] - times[0]) / (up.size - 1))


def response_statistics(t, x, duration_s=3 * 3600.0):
    """What a marine engineer reads off a response x(t): its std, significant amplitude
    (2 sigma), mean zero up-crossing period and most probable maximum over ``duration_s``
    (Rayleigh, narrow band)."""
    std = float(np.std(np.asarray(x, float)))
    tz = zero_upcrossing_period(t, x)
    mpm = most_probable_maximum(std, tz, duration_s) if np.isfinite(tz) else math.nan
    return {"std": std, "significant_amplitude": significant_amplitude(std),
            "zero_upcrossing_period_s": tz, "most_probable_maximum": mpm}
