"""Perfect preview: the true future motion, the upper bound on what prediction can give."""
import numpy as np


class PerfectPreview:
    """The true motion at the controller's samples (values, rates; samples x channels)."""

    name = "perfect"

    def __init__(self, values, rates, offset=0):
        self.values = np.asarray(values, dtype=float)
        self.rates = np.asarray(rates, dtype=float)
        self.offset = int(offset)

    def predict(self, k, n):
        k = k + self.offset
        if k + n >= self.values.shape[0]:
            raise ValueError(f"perfect preview: sample {k + n} is past the record "
                             f"({self.values.shape[0]} samples)")
        return self.values[k:k + n + 1], self.rates[k:k + n + 1]
