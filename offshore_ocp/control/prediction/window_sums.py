"""The sums a least-squares fit over a sliding window needs, kept by blocks of rows.

The multistep predictor refits every few samples on a window of thousands: forming its
normal equations from the rows each time costs rows x regressors^2 per fit, yet two fits
in a row share all but a few rows. Here the window's sums (count, column sums, X'X, X'T)
are the sum of whole blocks of ``block`` rows, each computed once and kept while the
window holds it, and of the partial blocks at the two ends, computed directly. The blocks
lie on fixed row numbers, so a fit's sums depend only on its rows, never on which fits came
before: a predictor refitted in any order gives the same numbers.

The caller removes a constant from each series (its first sample) before the rows are
formed: the centred sums then lose no digits to a large mean, such as a pulley 13 m above
the waterline moving by a metre.
"""
import numpy as np
from scipy import linalg


class WindowSums:
    """Block sums of one design (a function rows -> (X, T)), keyed by the design's shape."""

    def __init__(self, block):
        self.block = max(int(block), 1)
        self._blocks = {}

    def sums(self, key, design, rows):
        """(n, sum X, sum T, X'X, X'T) of ``design`` over ``rows`` (a range)."""
        B = self.block
        first, last = -(-rows.start // B), rows.stop // B          # the whole blocks [first, last)
        if first >= last:
            return _sums(*design(rows))
        parts = [self._block(key, design, b) for b in range(first, last)]
        for end in (range(rows.start, first * B), range(last * B, rows.stop)):
            if len(end):
                parts.append(_sums(*design(end)))
        self._drop_below(first)
        return tuple(sum(p[i] for p in parts) for i in range(5))

    def _block(self, key, design, b):
        if (key, b) not in self._blocks:
            self._blocks[key, b] = _sums(*design(range(b * self.block, (b + 1) * self.block)))
        return self._blocks[key, b]

    def _drop_below(self, first):
        for kb in [kb for kb in self._blocks if kb[1] < first]:
            del self._blocks[kb]


def _sums(X, T):
    return len(X), X.sum(0), T.sum(0), X.T @ X, X.T @ T


def centred_least_squares(sums, leave_out):
    """(means of X, of T, coefficients) of the centred least-squares fits of T on X from
    their sums (columns scaled to unit std, a 1e-10 relative ridge); the target columns
    named in ``leave_out`` (column index -> regressor left out) are fitted apart without that
    regressor, their coefficient there 0."""
    n, sx, st, sxx, sxt = sums
    mean_r, mean_t = sx / n, st / n
    centred = sxx - n * np.outer(mean_r, mean_r)
    scale = np.sqrt(np.maximum(np.diag(centred), 0.0) / n)
    scale[scale <= 1e-12 * max(float(scale.max()), 1e-300)] = 1.0
    gram = centred / np.outer(scale, scale)
    g = gram + 1e-10 * np.trace(gram) / gram.shape[0] * np.eye(gram.shape[0])
    cross = (sxt - n * np.outer(mean_r, mean_t)) / scale[:, None]
    coef = _solve(g, cross)
    for column, left in leave_out.items():
        keep = np.r_[0:left, left + 1:len(sx)]
        coef[:, column] = 0.0
        coef[keep, column] = _solve(g[np.ix_(keep, keep)], cross[keep, column])
    return mean_r, mean_t, coef / scale[:, None]


def _solve(g, rhs):
    return linalg.solve(g, rhs, assume_a="pos")
