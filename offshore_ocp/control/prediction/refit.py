"""What the fitted predictors share: their measured records, and refitting on a schedule."""
import numpy as np


def measured_records(records, who):
    """The measured records, (values, rates) or (values, rates, accelerations), as float
    arrays of one shape (samples x channels)."""
    out = tuple(np.asarray(r, dtype=float) for r in records)
    if len(out) < 2 or any(r.shape != out[0].shape for r in out):
        raise ValueError(f"{who} predictor: needs values and rates (and accelerations) of one shape")
    return out


class Refitted:
    """A predictor fitted at sample k for n steps ahead by ``_fit(k, n)``, again every
    ``refit_every`` samples and whenever n changes; ``fits`` counts the fits."""

    _fitted_at, _n, fits = None, None, 0

    def refit_if_due(self, k, n):
        if self._fitted_at is None or k - self._fitted_at >= self.refit_every or n != self._n:
            self._fit(k, n)
            self._fitted_at, self._n = k, n
            self.fits += 1
