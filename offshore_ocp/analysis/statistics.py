"""Amplitude measures of a simulated or optimised time series."""
import math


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
