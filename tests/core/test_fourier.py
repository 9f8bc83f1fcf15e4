"""Fourier analysis of sampled drive functions, offshore_ocp/drive_functions/fourier.py, (10.67)-(10.71)."""
import numpy as np
import pytest

from offshore_ocp.drive_functions import PseudoHarmonic
from offshore_ocp.drive_functions.fourier import evaluate_series, fourier_series, harmonic_parameters, sample_times

OMEGA = 0.52
PERIOD = 2 * np.pi / OMEGA
# one phase in each quadrant (and one on the axis where arctg(a/b) divides by zero)
X0 = -0.37
AMPS = np.array([1.3, 0.4, 0.25, 0.07, 0.02])
PHASES = np.array([0.6, 2.2, -2.5, -0.9, np.pi / 2])


def test_exact_recovery_of_a_trigonometric_polynomial():
    t = sample_times(PERIOD, 64)
    x = evaluate_series(X0, AMPS, PHASES, OMEGA, t)
    x0, A, ph = fourier_series(x, AMPS.size)
    assert x0 == pytest.approx(X0, abs=1e-13)
    np.testing.assert_allclose(A, AMPS, atol=1e-13)
    np.testing.assert_allclose(np.angle(np.exp(1j * (ph - PHASES))), 0.0, atol=1e-12)
    # asking for more harmonics than the polynomial has: the extra ones are zero
    _, A8, _ = fourier_series(x, 8)
    np.testing.assert_allclose(A8[AMPS.size:], 0.0, atol=1e-13)


def test_quadrant_is_kept_where_arctg_would_lose_it():
    t = sample_times(PERIOD, 32)
    for phase in (0.3, 2.8, -2.8, -0.3):          # quadrants I, II, III, IV
        x = 2.0 * np.sin(OMEGA * t + phase)
        _, A, ph = fourier_series(x, 1)
        assert A[0] == pytest.approx(2.0, abs=1e-13)
        assert ph[0] == pytest.approx(phase, abs=1e-12)
    # arctg(a / b) as (10.70) writes it would put the phase 2.8 (b < 0) at 2.8 - pi
    assert np.arctan(np.sin(2.8) / np.cos(2.8)) == pytest.approx(2.8 - np.pi)


def test_minimum_samples_for_exactness():
    # 2 l + 1 < N: with N = 2 l + 2 samples the polynomial of degree l is still exact
    l = 3
    t = sample_times(PERIOD, 2 * l + 2)
    x = evaluate_series(0.1, AMPS[:l], PHASES[:l], OMEGA, t)
    x0, A, ph = fourier_series(x, l)
    assert x0 == pytest.approx(0.1, abs=1e-13)
    np.testing.assert_allclose(A, AMPS[:l], atol=1e-12)


@pytest.mark.parametrize("N, l", [(5, 2), (6, 3), (7, 3), (2, 1), (1, 0)])
def test_too_many_harmonics_raise(N, l):
    with pytest.raises(ValueError, match="10.71"):
        fourier_series(np.ones(N), l)


@pytest.mark.parametrize("bad", [-1, 1.5])
def test_bad_harmonic_count(bad):
    with pytest.raises(ValueError):
        fourier_series(np.ones(16), bad)


def test_bad_samples():
    with pytest.raises(ValueError):
        fourier_series(np.ones((4, 4)), 1)
    with pytest.raises(ValueError):
        fourier_series(np.array([0.0, np.nan, 1.0, 2.0, 3.0]), 1)
    with pytest.raises(ValueError):
        sample_times(0.0, 10)


def test_constant_term_is_the_mean():
    x = np.random.default_rng(0).normal(size=50)
    assert fourier_series(x, 0)[0] == pytest.approx(x.mean())


def test_reconstruction_error_falls_with_the_number_of_harmonics():
    """A smooth periodic function (analytic: exponentially decaying coefficients)."""
    def f(t):
        return np.exp(0.8 * np.sin(OMEGA * t)) / (1.6 - np.cos(OMEGA * t + 0.4))
    t = sample_times(PERIOD, 256)
    t_check = np.linspace(0.0, PERIOD, 997)
    errors = []
    for l in (1, 2, 4, 6, 8, 12):
        x0, A, ph = fourier_series(f(t), l)
        errors.append(np.abs(evaluate_series(x0, A, ph, OMEGA, t_check) - f(t_check)).max())
    assert all(b < a for a, b in zip(errors, errors[1:])), errors
    assert errors[-1] < 1e-3 * errors[0]


def test_harmonic_parameters_layout_matches_the_drive_function():
    X = harmonic_parameters(X0, AMPS, PHASES, OMEGA)
    assert X.size == 1 + 3 * AMPS.size
    assert X[0] == X0
    np.testing.assert_allclose(X[1::3], AMPS)
    np.testing.assert_allclose(X[2::3], OMEGA * np.arange(1, AMPS.size + 1))
    np.testing.assert_allclose(X[3::3], PHASES)
    t = np.linspace(-3.0, 40.0, 211)
    np.testing.assert_allclose(PseudoHarmonic(AMPS.size).evaluate(X, t),
                               evaluate_series(X0, AMPS, PHASES, OMEGA, t), atol=1e-13)
    with pytest.raises(ValueError):
        harmonic_parameters(0.0, [1.0, 2.0], [0.0], OMEGA)
