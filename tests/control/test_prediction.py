"""The motion predictors: exact on what their models hold exactly, filters below the
MRU's noise, and the oscillator model's algebra."""
import numpy as np
import pytest
from conftest import PROBLEMS, problem_data
from scipy import linalg

from offshore_ocp.control.prediction import KalmanPredictor, MultistepPredictor, predictor_from_config
from offshore_ocp.control.prediction.multistep import fit_channel, order_rule
from offshore_ocp.control.prediction.oscillator_model import continuous_matrices as continuous
from offshore_ocp.control.prediction.oscillator_model import measurement_rows, sampled_oscillators, van_loan
from offshore_ocp.control.prediction.spectral_modes import Modes, identify_modes, noise_variance
from offshore_ocp.io.config import load_config, parse_config

T = 0.1
W1, W2 = 0.62, 0.91          # rad/s


def two_sines(n, noise=(0.0, 0.0, 0.0), seed=0):
    """Values, rates and accelerations of a sum of two sinusoids (one channel moving,
    one still), with white noise of the given standard deviations."""
    t = np.arange(n) * T
    x = 0.7 * np.sin(W1 * t + 0.3) + 0.4 * np.sin(W2 * t + 1.1)
    v = 0.7 * W1 * np.cos(W1 * t + 0.3) + 0.4 * W2 * np.cos(W2 * t + 1.1)
    a = -0.7 * W1**2 * np.sin(W1 * t + 0.3) - 0.4 * W2**2 * np.sin(W2 * t + 1.1)
    rng = np.random.default_rng(seed)
    exact = [np.column_stack([q, np.zeros(n)]) for q in (x, v, a)]
    measured = [q + rng.normal(0.0, s, q.shape) for q, s in zip(exact, noise)]
    return exact, measured


def test_multistep_is_exact_on_a_sum_of_sines():
    """Two sinusoids obey a 4th-order recursion: the direct fit reproduces the future at
    every step ahead and the now-sample to round-off; the still channel is held."""
    exact, _ = two_sines(3000)
    pred = MultistepPredictor(exact, T, order=8, window=1500)
    values, rates = pred.predict(2000, 30)
    scale = np.abs(exact[0]).max()
    assert np.abs(values - exact[0][2000:2031]).max() < 1e-6 * scale
    assert np.abs(rates - exact[1][2000:2031]).max() < 1e-6 * scale
    assert pred.fits == 1


def test_multistep_filters_the_noise_of_the_newest_sample():
    """With 1 cm / 1 cm/s / 2 cm/s^2 of white noise, the now-estimate and the steps ahead
    up to 1 s are well inside the position noise (the raw sample's error is the noise),
    under 0.6 of it."""
    exact, measured = two_sines(4000, (0.01, 0.01, 0.02), seed=3)
    pred = MultistepPredictor(measured, T, window=3000)
    errors = []
    for k in range(3300, 3900, 7):
        values, _ = pred.predict(k, 10)
        errors.append(values[:, 0] - exact[0][k:k + 11, 0])
    rms = np.sqrt(np.mean(np.square(errors), axis=0))
    assert rms.max() < 0.6 * 0.01          # 0.47 of the noise with this seed


def test_order_rule_spans_half_the_zero_crossing_period():
    t = np.arange(5000) * T
    w = 2 * np.pi / 8.0
    assert order_rule(np.sin(w * t), w * np.cos(w * t), T) == 40


def test_oscillator_rates_are_the_values_derivative():
    """The value, rate and acceleration rows are successive derivatives of one state:
    value F = rate and rate F = acceleration, exactly."""
    modes = Modes(np.array([0.5, 0.8]), np.array([0.05, 0.1]), np.array([0.2, 0.1]))
    F, _ = continuous(modes)
    value, rate, acc = measurement_rows(modes, ("value", "rate", "acceleration"))
    assert np.abs(value @ F - rate).max() == 0.0
    assert np.abs(rate @ F - acc).max() < 1e-15 * np.abs(acc).max()


def test_sampled_noise_keeps_the_identified_variance():
    """The sampled model's stationary covariance (discrete Lyapunov on Van Loan's A, Q)
    equals the continuous one, and the value's variance is each mode's identified one."""
    modes = Modes(np.array([0.5, 0.8]), np.array([0.05, 0.1]), np.array([0.2, 0.1]))
    F, G = continuous(modes)
    A, Q = van_loan(F, G, T)
    P_c = linalg.solve_continuous_lyapunov(F, -G @ G.T)
    P_d = linalg.solve_discrete_lyapunov(A, Q)
    assert np.abs(P_d - P_c).max() < 1e-9 * np.abs(P_c).max()
    assert np.diag(P_c)[[0, 4]] == pytest.approx(modes.variance, rel=1e-9)


def test_kalman_gain_is_the_riccati_fixed_point():
    """The steady-state gain's posterior covariance is left unchanged by one more step."""
    modes = Modes(np.array([0.6]), np.array([0.05]), np.array([0.3]))
    model = sampled_oscillators(modes, T, ("value", "rate"), [1e-4, 1e-4])
    F, G = continuous(modes)
    A, Q = van_loan(F, G, T)
    P = linalg.solve_discrete_are(A.T, model.C.T, Q, np.diag([1e-4, 1e-4]))
    S = model.C @ P @ model.C.T + np.diag([1e-4, 1e-4])
    P_next = A @ (P - P @ model.C.T @ np.linalg.solve(S, model.C @ P)) @ A.T + Q
    assert np.abs(P_next - P).max() < 1e-8 * np.abs(P).max()


def test_noise_floor_and_modes_are_identified():
    """White noise of std 1 cm on a two-sine record: the floor gives its variance within
    10 %; the modes' variances add up to the motion's and their frequencies lie at the sines'."""
    exact, measured = two_sines(6000, (0.01, 0.0, 0.0), seed=5)
    assert noise_variance(measured[0][:, 0], T) == pytest.approx(1e-4, rel=0.1)
    modes = identify_modes(measured[0][:, 0], T, 4)
    assert modes.variance.sum() == pytest.approx(np.var(exact[0][:, 0]), rel=0.05)
    heaviest = modes.omega[np.argsort(modes.variance)[-2:]]
    assert np.min(np.abs(heaviest[:, None] - [W1, W2]), axis=0).max() < 0.05


def test_kalman_filters_below_the_noise_and_predicts():
    """The Kalman predictor's now-estimate is well inside the 1 cm noise and its error
    1 s ahead stays below 5 % of the motion's std; its rates are its values' derivative and
    its accelerations the rates' (to the central difference's error)."""
    exact, measured = two_sines(4000, (0.01, 0.01, 0.02), seed=7)
    pred = KalmanPredictor(measured, T, modes=8, window=3000)
    now, ahead = [], []
    for k in range(3300, 3900, 7):
        values, rates = pred.predict(k, 10)
        now.append(values[0, 0] - exact[0][k, 0])
        ahead.append(values[10, 0] - exact[0][k + 10, 0])
        slope = np.gradient(values[:, 0], T)[1:-1]
        assert np.abs(slope - rates[1:-1, 0]).max() < 0.02 * np.abs(rates[:, 0]).max()
        acc = pred.accelerations()
        assert np.abs(np.gradient(rates[:, 0], T)[1:-1] - acc[1:-1, 0]).max() < 0.02 * np.abs(acc[:, 0]).max()
    assert np.sqrt(np.mean(np.square(now))) < 0.5 * 0.01
    assert np.sqrt(np.mean(np.square(ahead))) < 0.05 * np.std(exact[0][:, 0])


# the Kalman modes have a bandwidth: their free response decays, even on pure sines
TOLERANCE = {"multistep": 1e-3, "kalman": 1e-2, "autoregressive": 1e-3, "perfect": 0.0}


@pytest.mark.parametrize("kind", sorted(TOLERANCE))
def test_every_predictor_is_built_from_the_problem_file(kind):
    """Each ``closed_loop.mpc.predictor`` builds its predictor, which follows two noise-free
    sines over 2 s."""
    data = problem_data("aframe_mpc.yaml")
    data["closed_loop"]["mpc"]["predictor"] = kind
    mpc = parse_config(data).closed_loop.mpc
    exact, measured = two_sines(3000)
    pred = predictor_from_config(mpc, T, exact[:2], measured, offset=1500)
    values, rates = pred.predict(0, 20)
    assert pred.name == kind and values.shape == rates.shape == (21, 2)
    assert np.abs(values - exact[0][1500:1521]).max() <= TOLERANCE[kind] * np.abs(exact[0]).max()


def test_an_unknown_order_is_refused_by_the_schema():
    data = problem_data("aframe_mpc.yaml")
    data["closed_loop"]["mpc"]["multistep"] = {"order": 2}
    with pytest.raises(ValueError, match="order"):
        parse_config(data)


def coherent_channels(n, gains, phases, noise, seed):
    """Channels that answer one two-sine motion with their own gain and phase, each with
    white noise (values, rates)."""
    t = np.arange(n) * T
    rng = np.random.default_rng(seed)
    exact = [np.column_stack([g * (0.7 * f(W1 * t + 0.3 + p) * W1**d + 0.4 * f(W2 * t + 1.1 + p) * W2**d)
                              for g, p in zip(gains, phases)])
             for f, d in ((np.sin, 0), (np.cos, 1))]
    measured = [q + rng.normal(0.0, noise, q.shape) for q in exact]
    return exact, measured


def test_other_channels_of_the_same_sea_sharpen_the_prediction():
    """Six channels of one motion under independent noise: with 10 samples of the other
    channels in each regressor the RMS error over all channels and 0.1-2 s ahead falls
    below 85 % of the lone channels' (0.72 with this seed)."""
    exact, measured = coherent_channels(4000, (1.0, 0.6, 1.4, 0.8, 1.1, 0.5), (0.0, 0.4, 1.0, 1.9, 2.5, 3.0),
                                        0.02, seed=11)
    rms = {}
    for q in (0, 10):
        pred = MultistepPredictor(measured, T, window=3000, cross_order=q)
        errors = []
        for k in range(3300, 3900, 7):
            values, _ = pred.predict(k, 20)
            errors.append(values - exact[0][k:k + 21])
        rms[q] = np.sqrt(np.mean(np.square(np.asarray(errors)[:, 1:])))
    assert rms[10] < 0.85 * rms[0]


def test_the_crane_takes_the_other_dofs_by_default():
    assert load_config(PROBLEMS / "jib_crane_mpc.yaml").closed_loop.mpc.multistep.cross_order == 20
    assert load_config(PROBLEMS / "aframe_mpc.yaml").closed_loop.mpc.multistep.cross_order == 0


@pytest.mark.parametrize("cross_order", [0, 4])
def test_the_multistep_predictions_at_once_are_the_calls_one_by_one(cross_order):
    """``predict_many`` refits at the samples where calls one by one would (a repeated
    first sample, as while the delay buffer fills, and a block across refits) and gives
    their predictions to the last bit, however the samples are grouped."""
    _, measured = coherent_channels(2600, (1.0, 0.6, 1.4), (0.0, 0.4, 1.0), 0.02, seed=5)
    seen = np.r_[[400, 400, 400], np.arange(400, 2500)]
    one = MultistepPredictor(measured, T, window=300, refit_every=70, cross_order=cross_order)
    pairs = [one.predict(int(k), 12) for k in seen]
    many = MultistepPredictor(measured, T, window=300, refit_every=70, cross_order=cross_order)
    values, rates = many.predict_many(seen, 12)
    assert many.fits == one.fits == 1 + (seen[-1] - 400) // 70
    assert np.array_equal(values, [v for v, _ in pairs]) and np.array_equal(rates, [r for _, r in pairs])
    tail = MultistepPredictor(measured, T, window=300, refit_every=70, cross_order=cross_order)
    split = np.vstack([tail.predict_many(seen[:500], 12)[0], tail.predict_many(seen[500:], 12)[0]])
    assert np.array_equal(split, values)


def test_the_fit_from_kept_block_sums_is_the_fit_from_the_window_alone():
    """A predictor refitted 25 times, its normal equations summed from kept blocks, fits
    at its last refit what a fit from that window's rows alone gives, to round-off."""
    _, measured = coherent_channels(3000, (1.0, 0.6), (0.0, 0.4), 0.02, seed=8)
    pred = MultistepPredictor(measured, T, window=900, refit_every=40, cross_order=3)
    for k in range(1000, 2001):
        values, _ = pred.predict(k, 15)
    series = [r[:, 0] for r in pred.records]
    alone = fit_channel(series, 2000, 15, 900, T, others=pred._others(0), cross_order=3)
    kept = pred._models[0]
    assert pred.fits == 26 and (kept.p, kept.q) == (alone.p, alone.q)
    for a, b in ((kept.b, alone.b), (kept.now_value[1], alone.now_value[1]), (kept.mean_r, alone.mean_r)):
        assert np.abs(a - b).max() <= 1e-8 * np.abs(b).max()
