"""The AR reference predictor: an AR(p) model per channel, x_k = sum_i a_i x_{k-i} (mean
removed), fitted online by least squares for the one-step error on a sliding window of the
measured samples and refitted every ``refit_every`` samples; the n-step prediction is one
matrix-vector product (the companion matrix's powers, formed at each fit). AR models are
the usual short-term predictor of vessel motion (e.g. Fossen, Handbook of Marine Craft
Hydrodynamics and Motion Control, 2011). Values and rates get an AR model each, fitted
and iterated apart: the prediction is not made consistent (the rate need not be the
values' derivative), and noise on the newest sample passes into every step ahead.
"""
import numpy as np

from .refit import Refitted


def fit_ar(x, order):
    """Least-squares AR coefficients a (x_k ~ sum_i a_i x_{k-i}) of a zero-mean series."""
    x = np.asarray(x, dtype=float)
    if x.size <= 2 * order:
        raise ValueError(f"AR({order}) needs more than {2 * order} samples, got {x.size}")
    rows = np.lib.stride_tricks.sliding_window_view(x[:-1], order)[:, ::-1]   # x_{k-1} .. x_{k-p}
    a, *_ = np.linalg.lstsq(rows, x[order:], rcond=None)
    return a


def prediction_matrix(a, n):
    """M (n x p) with M @ [x_k, x_{k-1}, .., x_{k-p+1}] = the AR model's next n samples
    (the first rows of the companion matrix's powers)."""
    p = a.size
    C = np.zeros((p, p))
    C[0] = a
    C[1:, :-1] = np.eye(p - 1)
    M = np.empty((n, p))
    row = np.eye(p)
    for j in range(n):
        row = C @ row
        M[j] = row[0]
    return M


class AutoregressivePredictor(Refitted):
    """AR(order) per channel on the measured records of values and rates (the pulley's
    position and velocity, or the vessel's six DOFs and their rates), sampled every ``dt``.

    ``position``, ``velocity``: the records the motion reference unit gives, one row per
    controller sample, step k at row k + ``offset`` (the predictor reads only rows up to
    there). Refitted on the
    last ``window`` samples every ``refit_every`` samples; channels whose motion is below
    ``still`` (std) are held at their last value."""

    name = "autoregressive"

    def __init__(self, position, velocity, dt, order=24, window=1200, refit_every=100, still=1e-4,
                 offset=0):
        self.offset = int(offset)
        self.records = (np.asarray(position, dtype=float), np.asarray(velocity, dtype=float))
        self.dt = float(dt)
        self.order, self.window, self.refit_every = int(order), int(window), int(refit_every)
        if self.order < 1 or self.window <= 2 * self.order or self.refit_every < 1:
            raise ValueError("AR predictor: needs order >= 1, window > 2 order, refit_every >= 1")
        self.still = float(still)
        self._models = None

    def _fit(self, k, n):
        lo = max(0, k + 1 - self.window)
        models = []
        for record in self.records:
            for axis in range(record.shape[1]):
                x = record[lo:k + 1, axis]
                mean = float(x.mean())
                if x.std() < self.still or x.size <= 2 * self.order:
                    models.append((mean, None))
                else:
                    models.append((mean, prediction_matrix(fit_ar(x - mean, self.order), n)))
        self._models = models

    def predict(self, k, n):
        k = k + self.offset
        self.refit_if_due(k, n)
        out = np.empty((2, n + 1, self.records[0].shape[1]))
        i = 0
        for c, record in enumerate(self.records):
            past = record[max(0, k + 1 - self.order):k + 1][::-1]     # newest first
            for axis in range(record.shape[1]):
                mean, M = self._models[i]
                i += 1
                out[c, 0, axis] = past[0, axis]
                if M is None or past.shape[0] < self.order:
                    out[c, 1:, axis] = past[0, axis]
                else:
                    out[c, 1:, axis] = mean + M @ (past[:, axis] - mean)
        return out[0], out[1]
