"""Kalman prediction on a sum of damped oscillators identified from the MRU's spectrum.

Every ``refit_every`` samples, each channel's modes and noise levels are identified from
the last ``window`` samples of its measured values (``spectral_modes.py``) and the sampled
model with its steady-state gain is formed (``oscillator_model.py``); the filter is then
run again over the last ``burn_in`` samples from rest, so a new set of frequencies takes
over with a settled state. Between refits every new sample costs one filter update; the
prediction n steps on is the model's free response, x_{k+h} = A^h x_k, whose value and
rate rows are stacked at each fit into one matrix. The now-sample is the filtered one;
:meth:`KalmanPredictor.accelerations` gives the accelerations the same state predicts.
"""
import numpy as np

from .oscillator_model import measurement_rows, sampled_oscillators
from .refit import Refitted, measured_records
from .spectral_modes import identify_modes, noise_variance

CHANNELS = ("value", "rate", "acceleration")
MIN_NOISE = 1e-10          # of the channel's variance: keeps the Riccati equation well posed


class ChannelFilter:
    """One channel's sampled model, state and stacked prediction rows (values, rates and
    accelerations at h = 0 .. n)."""

    def __init__(self, model, acceleration, mean, n):
        self.model, self.mean = model, mean
        self.x = np.zeros(model.A.shape[0])
        powers = [np.eye(model.A.shape[0])]
        for _ in range(n):
            powers.append(model.A @ powers[-1])
        self.ahead = np.vstack([np.stack([row @ P for P in powers]) for row in (model.value, model.rate)])
        self.acceleration_ahead = np.stack([acceleration @ P for P in powers])

    def update(self, y):
        self.x = self.model.A @ self.x
        self.x += self.model.K @ (y - self.mean - self.model.C @ self.x)


def fit_filter(series, dt, modes, n):
    """The :class:`ChannelFilter` of one channel (``series``: its records on the window),
    or None when it does not move above its noise."""
    used = CHANNELS[:len(series)]
    try:
        found = identify_modes(series[0], dt, modes, MIN_NOISE * float(np.var(series[0])))
    except ValueError:
        return None
    noise = [found.noise_variance] + [max(noise_variance(s, dt), MIN_NOISE * float(np.var(s))) for s in series[1:]]
    model = sampled_oscillators(found, dt, used, noise)
    mean = np.r_[series[0].mean(), np.zeros(len(series) - 1)]     # rates and accelerations have none
    return ChannelFilter(model, measurement_rows(found, ("acceleration",))[0], mean, n)


class KalmanPredictor(Refitted):
    """Kalman filter and prediction per channel on identified oscillators (module notes).

    ``records``: (values, rates) or (values, rates, accelerations) as measured, samples x
    channels, step k at row k + ``offset``; ``dt`` the sample period; ``modes`` the number
    of oscillators per channel; ``window``, ``refit_every``, ``burn_in`` in samples."""

    name = "kalman"

    def __init__(self, records, dt, modes=12, window=3000, refit_every=100, burn_in=600, offset=0):
        self.records = measured_records(records, "kalman")
        self.dt, self.modes = float(dt), int(modes)
        self.window, self.refit_every, self.burn_in = int(window), int(refit_every), int(burn_in)
        self.offset = int(offset)
        if self.modes < 1 or self.refit_every < 1 or self.burn_in < 1:
            raise ValueError("kalman predictor: needs modes, refit_every and burn_in >= 1")
        self._filters, self._at = None, None

    def _fit(self, k, n):
        lo = max(0, k + 1 - self.window)
        self._filters = [fit_filter([r[lo:k + 1, j] for r in self.records], self.dt, self.modes, n)
                         for j in range(self.records[0].shape[1])]
        self._at = max(0, k - self.burn_in)

    def _advance(self, k):
        for i in range(self._at + 1, k + 1):
            y = [r[i] for r in self.records]
            for j, f in enumerate(self._filters):
                if f is not None:
                    f.update(np.array([c[j] for c in y]))
        self._at = k

    def predict(self, k, n):
        k = k + self.offset
        self.refit_if_due(k, n)
        self._advance(k)
        channels = self.records[0].shape[1]
        values, rates = np.empty((n + 1, channels)), np.empty((n + 1, channels))
        for j, f in enumerate(self._filters):
            if f is None:
                values[:, j], rates[:, j] = self.records[0][k, j], self.records[1][k, j]
                continue
            out = f.ahead @ f.x
            values[:, j], rates[:, j] = f.mean[0] + out[:n + 1], out[n + 1:]
        return values, rates

    def accelerations(self):
        """The accelerations at the samples of the last ``predict`` (the same state's:
        the rates' derivative), (n + 1) x channels; NaN for channels held still."""
        out = np.full((self._n + 1, self.records[0].shape[1]), np.nan)
        for j, f in enumerate(self._filters):
            if f is not None:
                out[:, j] = f.acceleration_ahead @ f.x
        return out
