"""Amplitude measures of a simulated or optimised time series."""


def half_peak_to_peak(t, z, horizon):
    """Half the peak-to-peak of z over the second half of the horizon."""
    late = t >= horizon / 2 - 1e-12
    return float((z[late].max() - z[late].min()) / 2)
