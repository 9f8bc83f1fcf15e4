"""Fourier analysis of a sampled periodic drive function, eqs. (10.67)-(10.71).

From N samples x_i = x(i T / N), i = 0..N-1, over one period T the series (10.67)

    x(t) = x_0 + sum_{v=1..l} X_v sin(v omega t + phi_v),   omega = 2 pi / T,

has the constant term (10.68) x_0 = mean(x_i) and, with

    a_v = 2/N sum_i x_i cos(2 pi v i / N),   b_v = 2/N sum_i x_i sin(2 pi v i / N),

the amplitude (10.69) X_v = sqrt(a_v^2 + b_v^2) and the phase (10.70). Since
X_v sin(v omega t + phi_v) = X_v sin(phi_v) cos(v omega t) + X_v cos(phi_v) sin(v omega t),
a_v multiplies the cosine and b_v the sine: phi_v = atan2(a_v, b_v). (10.70) writes
arctg(a_v / b_v), which only gives phi_v up to pi (the sign of b_v is lost); atan2 keeps
the quadrant. The number of harmonics must satisfy 2 l + 1 < N (10.71): 2 l + 1
coefficients from N samples, and l below the Nyquist index N / 2, where the discrete
sums are exact for every trigonometric polynomial of degree l.
"""
import numpy as np


def sample_times(period, samples, t0=0.0):
    """The N sample times t0 + i T / N, i = 0..N-1, of one period (the end point excluded)."""
    samples = int(samples)
    if samples < 1:
        raise ValueError("need at least one sample")
    if not period > 0:
        raise ValueError("the period must be positive")
    return float(t0) + np.arange(samples) * (float(period) / samples)


def fourier_series(samples, harmonics):
    """(x_0, amplitudes X_1..X_l, phases phi_1..phi_l) of (10.67)-(10.70).

    ``samples``: x_i at t_i = i T / N over one period, i = 0..N-1 (1-D).
    ``harmonics``: l >= 0; raises ValueError unless 2 l + 1 < N (10.71).
    Amplitudes are >= 0, phases in (-pi, pi].
    """
    x = np.asarray(samples, dtype=float)
    if x.ndim != 1:
        raise ValueError("samples must be a 1-D array over one period")
    N = x.size
    l = int(harmonics)
    if l != harmonics or l < 0:
        raise ValueError(f"the number of harmonics must be a non-negative integer, got {harmonics!r}")
    if not 2 * l + 1 < N:
        raise ValueError(f"{l} harmonics need more than {2 * l + 1} samples (2 l + 1 < N, "
                         f"eq. 10.71); got N = {N}")
    if not np.all(np.isfinite(x)):
        raise ValueError("samples must be finite")
    x0 = float(np.mean(x))                                     # (10.68)
    i = np.arange(N)
    v = np.arange(1, l + 1).reshape(-1, 1)
    arg = 2.0 * np.pi * v * i / N
    a = 2.0 / N * (np.cos(arg) @ x)
    b = 2.0 / N * (np.sin(arg) @ x)
    amplitudes = np.hypot(a, b)                                # (10.69)
    phases = np.arctan2(a, b)                                  # (10.70), quadrant kept
    return x0, amplitudes, phases


def harmonic_parameters(x0, amplitudes, phases, omega):
    """The pseudo-harmonic vector [A_0, A_1, w_1, phi_1, ..., A_l, w_l, phi_l] (10.39.2)
    of the series (10.67), with w_v = v omega (omega = 2 pi / T, the lowest frequency)."""
    amplitudes = np.asarray(amplitudes, dtype=float).reshape(-1)
    phases = np.asarray(phases, dtype=float).reshape(-1)
    if amplitudes.size != phases.size:
        raise ValueError("one phase per amplitude")
    out = [float(x0)]
    for v, (A, phi) in enumerate(zip(amplitudes, phases), start=1):
        out += [float(A), v * float(omega), float(phi)]
    return np.array(out)


def evaluate_series(x0, amplitudes, phases, omega, t):
    """x(t) of (10.67) (numeric)."""
    t = np.asarray(t, dtype=float)
    out = np.full_like(t, float(x0))
    for v, (A, phi) in enumerate(zip(amplitudes, phases), start=1):
        out = out + A * np.sin(v * omega * t + phi)
    return out
