"""A case's statistics (std, zero up-crossing period, most probable maximum) and the
operability criteria on them."""
import math

import numpy as np
import pytest

from offshore_ocp.analysis.statistics import response_statistics, zero_upcrossing_period
from offshore_ocp.motion.spectrum import jonswap
from offshore_ocp.operability.criteria import Criterion, check


def test_zero_upcrossing_period_of_a_sine():
    t = np.arange(0.0, 100.0, 0.05)
    assert zero_upcrossing_period(t, 0.3 + np.sin(2 * np.pi * t / 7.3)) == pytest.approx(7.3, rel=1e-6)
    assert math.isnan(zero_upcrossing_period(t, t))           # crosses its mean once


def test_a_random_sea_matches_its_spectral_moments():
    """Tz = 2 pi sqrt(m0 / m2) and std = sqrt(m0) of a JONSWAP sea, synthesised from 400
    random-phase components over 2 h. Over seeds 1, 2, 3 and 7 the estimates were within
    0.5 % (std) and 3.5 % (Tz) of the moments: the bounds leave room for that scatter."""
    hs, tp = 2.5, 9.0
    w = np.linspace(0.3, 2.5, 400)
    dw = w[1] - w[0]
    s = jonswap(w, hs, tp)
    amplitude = np.sqrt(2 * s * dw)
    phase = np.random.default_rng(7).uniform(0, 2 * np.pi, w.size)
    t = np.arange(0.0, 7200.0, 0.25)
    eta = (amplitude[None, :] * np.cos(w[None, :] * t[:, None] + phase[None, :])).sum(axis=1)
    m0, m2 = (s * dw).sum(), (w**2 * s * dw).sum()
    stats = response_statistics(t, eta)
    assert stats["std"] == pytest.approx(math.sqrt(m0), rel=0.03)
    assert stats["significant_amplitude"] == 2 * stats["std"]
    assert stats["zero_upcrossing_period_s"] == pytest.approx(2 * math.pi * math.sqrt(m0 / m2), rel=0.06)
    n = 3 * 3600 / stats["zero_upcrossing_period_s"]
    assert stats["most_probable_maximum"] == pytest.approx(stats["std"] * math.sqrt(2 * math.log(n)))


def test_criteria_pass_fail_and_refuse_unknown_statistics():
    stats = {"load_heave_std_m": 0.04, "efficiency_pct": 94.0, "min_rope_tension_fraction": math.nan}
    criteria = [Criterion("load_heave_std_m", maximum=0.05), Criterion("efficiency_pct", minimum=95.0)]
    assert check(stats, criteria) == (False, ["efficiency_pct"])
    assert check(stats, criteria[:1]) == (True, [])
    # a statistic that could not be had fails its criterion
    assert check(stats, [Criterion("min_rope_tension_fraction", minimum=0.1)]) == (False, ["min_rope_tension_fraction"])
    with pytest.raises(ValueError, match="max_rope_tension_kN: not a statistic"):
        check(stats, [Criterion("max_rope_tension_kN", maximum=1500)])
    with pytest.raises(ValueError, match="needs min or max"):
        Criterion("efficiency_pct")
    with pytest.raises(ValueError, match="above max"):
        Criterion("efficiency_pct", minimum=2, maximum=1)
