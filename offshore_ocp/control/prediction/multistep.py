"""Direct multi-step linear prediction from every channel the MRU measures.

For each motion channel (a pulley axis, a vessel DOF) the regressor at sample k is the
last p samples of each measured record of that channel, newest first,

    r_k = [x_k .. x_{k-p+1}, v_k .. v_{k-p+1}, (a_k .. a_{k-p+1})],

and the prediction h steps ahead is linear in it, x_hat_{k+h} = m_x,h + (r_k - m_r) b_x,h
(and the same for the rate). The coefficients minimise the sum over h = 1 .. n of the
squared prediction errors on the fitting window; that sum separates by h, so it is one
least-squares problem per step ahead (the "direct" strategy of multi-step forecasting,
Chevillon, J. Economic Surveys 21, 2007). Fitting each step ahead on its own error, not
iterating a one-step model, is what makes this the best linear predictor of that form
when the records are noisy: the MRU's white noise on the target sample is independent of
the regressor, so the fit converges to the best estimate of the true motion.

The now-sample (h = 0) is estimated the same way from the regressor without the target's
own newest sample, so its noise is not passed on: the first rows are filtered too.

The rule for order and window: p spans half the motion's mean zero-crossing period,
T_z = 2 pi std(x) / std(v) of the channel's record, p = T_z / (2 T) clipped to
[MIN_ORDER, MAX_ORDER]; the window holds at least ROWS_PER_COEFFICIENT rows per
coefficient (the least-squares excess error is about coefficients / rows), 300 s at
10 Hz unless asked otherwise; while the record is shorter (at the start) the other
channels' samples, then the channel's own, are cut to what it holds.

The other channels (``cross_order`` samples of each of their records): a vessel's DOFs,
or a point's three axes, are all responses to the same waves (in a long-crested sea,
linear filters of one elevation record), so the other channels' samples carry the same
motion under independent noise.
"""
import numpy as np

from .refit import Refitted, measured_records
from .window_sums import WindowSums, centred_least_squares

MIN_ORDER, MAX_ORDER = 4, 60
ROWS_PER_COEFFICIENT = 5
STILL = 1e-9            # a channel whose records all have a smaller std is held


def order_rule(values, rates, dt):
    """p = T_z / (2 T), T_z = 2 pi std(x) / std(v) (clipped to [MIN_ORDER, MAX_ORDER])."""
    sx, sv = float(np.std(values)), float(np.std(rates))
    if sv <= 0.0:
        return MIN_ORDER
    tz = 2.0 * np.pi * sx / sv
    return int(np.clip(round(tz / (2.0 * dt)), MIN_ORDER, MAX_ORDER))


def lagged(series, p, rows):
    """The rows x p matrix of [s_i, s_{i-1} .. s_{i-p+1}] for i in ``rows`` (a range)."""
    windows = np.lib.stride_tricks.sliding_window_view(series[rows.start - p + 1:rows.stop], p)
    return windows[:, ::-1]


class ChannelModel:
    """The fitted coefficients of one channel: its order p and the other channels' q,
    means, b (regressor x 2n: values then rates at h = 1 .. n), and the now-sample's two
    coefficient vectors."""

    def __init__(self, p, q, mean_r, mean_t, b, now_value, now_rate):
        self.p, self.q, self.mean_r, self.mean_t, self.b = p, q, mean_r, mean_t, b
        self.now_value, self.now_rate = now_value, now_rate


def sizes(n_rows, n_own, n_other, p, q):
    """(p, q) cut until the record's ``n_rows(p, q)`` rows hold ROWS_PER_COEFFICIENT per
    coefficient: the other channels' samples first, then the own ones; None if even
    MIN_ORDER own samples do not fit."""
    while n_rows(p, q) < ROWS_PER_COEFFICIENT * (p * n_own + q * n_other + 1):
        if q > 0:
            q -= 1
        elif p > MIN_ORDER:
            p -= 1
        else:
            return None
    return p, q


def fit_channel(series, k, n, window, dt, order=None, others=(), cross_order=0, sums=None):
    """The :class:`ChannelModel` of one channel (``series``: its measured records, and
    ``cross_order`` samples of each record in ``others``) on samples up to k; None when
    the channel does not move or the record is too short. ``sums``: the channel's
    :class:`WindowSums`, kept between its fits."""
    lo0 = max(0, k + 1 - window)
    if max(float(np.std(s[lo0:k + 1])) for s in series) < STILL:
        return None
    p = order or order_rule(series[0][lo0:k + 1], series[1][lo0:k + 1], dt)

    def rows_of(p, q):
        return range(max(lo0 + max(p, q) - 1, 0), k - n + 1)
    fitted = sizes(lambda p, q: len(rows_of(p, q)), len(series), len(others), p, cross_order if others else 0)
    if fitted is None:
        return None
    p, q = fitted
    own = [s - s[0] for s in series]
    cross = [s - s[0] for s in others] if q else []

    def design(rows):
        X = np.hstack([lagged(s, p, rows) for s in own] + [lagged(s, q, rows) for s in cross])
        ahead = [np.stack([s[rows.start + h:rows.stop + h] for h in range(1, n + 1)], axis=1) for s in own[:2]]
        return X, np.hstack(ahead + [s[rows.start:rows.stop, None] for s in own[:2]])
    rows = rows_of(p, q)
    sums = sums or WindowSums(len(rows))
    # the now-sample of the values (column 2n) and of the rates (2n + 1) without their own newest sample
    mean_r, mean_t, coef = centred_least_squares(sums.sums((p, q, n), design, rows), {2 * n: 0, 2 * n + 1: p})
    firsts = [s[0] for s in series] + ([s[0] for s in others] if q else [])
    mean_r = mean_r + np.repeat(firsts, [p] * len(series) + [q] * (len(firsts) - len(series)))
    mean_t = mean_t + np.repeat(firsts[:2] * 2, [n, n, 1, 1])
    now_value, now_rate = ((mean_t[2 * n + c], coef[:, 2 * n + c]) for c in (0, 1))
    return ChannelModel(p, q, mean_r, mean_t[:2 * n], coef[:, :2 * n], now_value, now_rate)


class MultistepPredictor(Refitted):
    """Direct multi-step prediction per channel (see the module notes).

    ``records``: the measured records, (values, rates) or (values, rates, accelerations),
    samples x channels each, step k at row k + ``offset``; ``dt`` the sample period;
    ``order``: None for the rule; ``window`` samples fitted on, refitted every
    ``refit_every`` samples. Channels that do not move, or a record still too short for
    the fit, are held at their newest values."""

    name = "multistep"

    def __init__(self, records, dt, order=None, window=3000, refit_every=100, offset=0, cross_order=0):
        self.records = measured_records(records, "multistep")
        self.dt, self.order, self.window = float(dt), order, int(window)
        self.refit_every, self.offset, self.cross_order = int(refit_every), int(offset), int(cross_order)
        if self.refit_every < 1 or (order is not None and not MIN_ORDER <= order <= MAX_ORDER):
            raise ValueError(f"multistep predictor: needs refit_every >= 1 and order in "
                             f"[{MIN_ORDER}, {MAX_ORDER}] or None")
        self._models, self._block = None, None
        self._sums = [WindowSums(self.refit_every) for _ in range(self.records[0].shape[1])]

    def _others(self, j):
        return [r[:, i] for r in self.records for i in range(r.shape[1]) if i != j]

    def _fit(self, k, n):
        self._models = [fit_channel([r[:, j] for r in self.records], k, n, self.window, self.dt, self.order,
                                    self._others(j) if self.cross_order else (), self.cross_order, self._sums[j])
                        for j in range(self.records[0].shape[1])]

    def predict_many(self, ks, n):
        """``predict`` at each sample of the nondecreasing ``ks`` at once (refitted where the
        calls one by one would be): values and rates, len(ks) x (n + 1) x channels."""
        ks = np.asarray(ks, dtype=int) + self.offset
        shape = (len(ks), n + 1, self.records[0].shape[1])
        values, rates = np.empty(shape), np.empty(shape)
        start = 0
        while start < len(ks):
            self.refit_if_due(int(ks[start]), n)
            stop = start + int(np.searchsorted(ks[start:], self._fitted_at + self.refit_every))
            first, block_values, block_rates = self._fitted_block(n)
            rows = ks[start:stop] - first
            values[start:stop], rates[start:stop] = block_values[rows], block_rates[rows]
            start = stop
        return values, rates

    def predict(self, k, n):
        k = k + self.offset
        self.refit_if_due(k, n)
        first, values, rates = self._fitted_block(n)
        return values[k - first].copy(), rates[k - first].copy()

    def _fitted_block(self, n):
        """(first sample, values, rates) of the predictions at every sample the last fit
        serves, computed once per fit: one product per channel, so every way of asking
        (one sample, many, in any grouping) gets the same numbers to the last bit."""
        if self._block is None or self._block[0] != self.fits:
            first = self._fitted_at
            ks = np.arange(first, min(first + self.refit_every, self.records[0].shape[0]))
            shape = (len(ks), n + 1, self.records[0].shape[1])
            values, rates = np.empty(shape), np.empty(shape)
            self._predict_block(ks, n, values, rates)
            self._block = (self.fits, first, values, rates)
        return self._block[1:]

    def _predict_block(self, ks, n, values, rates):
        channels = self.records[0].shape[1]
        for j, model in enumerate(self._models):
            if model is None:
                values[:, :, j], rates[:, :, j] = self.records[0][ks, j, None], self.records[1][ks, j, None]
                continue
            own = [rec[ks[:, None] - np.arange(model.p), j] for rec in self.records]
            cross = [rec[ks[:, None] - np.arange(model.q), i] for rec in self.records for i in range(channels)
                     if i != j] if model.q else []
            r = np.hstack(own + cross) - model.mean_r
            ahead = model.mean_t + r @ model.b
            values[:, 0, j] = model.now_value[0] + r @ model.now_value[1]
            rates[:, 0, j] = model.now_rate[0] + r @ model.now_rate[1]
            values[:, 1:, j], rates[:, 1:, j] = ahead[:, :n], ahead[:, n:]
