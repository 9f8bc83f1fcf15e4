"""Scatter diagrams (metocean-stats format), workability, and the Rayleigh statistics."""
import math

import numpy as np
import pytest

from offshore_ocp.analysis.statistics import most_probable_maximum, significant_amplitude
from offshore_ocp.operability.scatter import ScatterDiagram, read_metocean_stats, workability, workable


def test_the_shipped_table_reads_as_published():
    d = read_metocean_stats()
    np.testing.assert_array_equal(d.hs_edges_m, np.arange(15.0))
    np.testing.assert_array_equal(d.tp_edges_s, np.arange(2.0, 24.0))
    assert d.total == pytest.approx(0.9992, abs=1e-12)          # the README's 99.92 %
    # rows ascend in Hs; each row sum matches its label's marginal within the cells' rounding
    assert d.probability[0].sum() == pytest.approx(0.1187, abs=21 * 0.00005 + 0.00005)
    assert d.probability[1].sum() == pytest.approx(0.3542, abs=21 * 0.00005 + 0.00005)
    assert d.probability[-1].sum() == 0.0


def test_workability_counts_the_cells_below_the_limit():
    d = read_metocean_stats()
    # Hs limit 2 m at every Tp: the 0-1 and 1-2 m rows' cells (11.86 % + 35.39 %, the
    # file's cells; its rounded row labels say 11.87 % and 35.42 %) of 99.92 %
    assert workability(d, [5, 20], [2.0, 2.0]) == pytest.approx((11.86 + 35.39) / 99.92, rel=1e-9)
    assert workability(d, [5, 20], [1e3, 1e3]) == pytest.approx(1.0, rel=1e-12)
    assert workability(d, [5, 20], [0.5, 0.5]) == 0.0
    # alpha scales the limit: 0.5 x 4 m is the same as 2 m
    assert workability(d, [5, 20], [4.0, 4.0], alpha=0.5) == workability(d, [5, 20], [2.0, 2.0])
    shares = [workability(d, [5, 20], [h, h]) for h in np.linspace(0, 14, 29)]
    # a larger limit adds cells (the sums may differ in the last bit where it adds empty ones)
    assert all(b >= a - 1e-12 for a, b in zip(shares, shares[1:]))
    assert shares[-1] == pytest.approx(1.0) and shares[0] == 0.0


def test_a_limit_that_varies_with_tp_on_a_small_diagram():
    p = np.array([[0.1, 0.2], [0.3, 0.4]])          # Hs 0-1, 1-2 m x Tp 4-6, 6-8 s
    d = ScatterDiagram(np.array([0.0, 1.0, 2.0]), np.array([4.0, 6.0, 8.0]), p)
    # limit 1 m at Tp 5 s, 2 m at Tp 7 s: the long-period column is workable up to 2 m
    mask = workable(d, [5.0, 7.0], [1.0, 2.0])
    np.testing.assert_array_equal(mask, [[True, True], [False, True]])
    assert workability(d, [5.0, 7.0], [1.0, 2.0]) == pytest.approx(0.7, rel=1e-12)


@pytest.mark.parametrize("text, reason", [
    ("HS,1-2 | 1%\n0-1 | 1%,1.0\n", "HS/TP"),
    ("HS/TP,1-2 | 1%,3-4 | 1%\n0-1 | 1%,1.0,1.0\n", "contiguous"),
    ("HS/TP,1-2 | 1%\n0-1 | 1%,1.0,2.0\n", "cells"),
    ("HS/TP,1-2 | 1%\n0-1 | 1%,-1.0\n", "finite"),
])
def test_bad_tables_are_refused_naming_the_file(tmp_path, text, reason):
    path = tmp_path / "scatter.csv"
    path.write_text(text)
    with pytest.raises(ValueError, match=reason) as err:
        read_metocean_stats(path)
    assert str(path) in str(err.value)


def test_most_probable_maximum_is_the_mode_of_the_largest_rayleigh_amplitude():
    sigma, tz, duration = 0.3, 10.0, 3 * 3600.0
    n = duration / tz
    assert most_probable_maximum(sigma, tz, duration) == pytest.approx(sigma * math.sqrt(2 * math.log(n)))
    # the mode of the largest of n Rayleigh amplitudes, found on a fine grid, is within
    # 1 % of sigma sqrt(2 ln n) for n ~ 1000 (the formula is its large-n form)
    x = np.linspace(0.5, 6.0, 200001) * sigma
    F = 1 - np.exp(-x**2 / (2 * sigma**2))
    log_density = math.log(n) + (n - 1) * np.log(F) + np.log(x / sigma**2) - x**2 / (2 * sigma**2)
    mode = x[np.argmax(log_density)]
    assert most_probable_maximum(sigma, tz, duration) == pytest.approx(mode, rel=1e-2)
    assert significant_amplitude(sigma) == 2 * sigma
    with pytest.raises(ValueError):
        most_probable_maximum(sigma, tz, 5.0)
