"""Reel-lay operability cases: the irregular swaying, batch independence, the schema's checks."""
import math

import numpy as np
import pytest
from conftest import problem_data

from offshore_ocp.analysis.cases import Case
from offshore_ocp.devices.reel_lay import operability
from offshore_ocp.devices.reel_lay.irregular_swaying import SwayingComponents, pitch_components, swaying_sum
from offshore_ocp.devices.reel_lay.problem import knowledge_from_config, loop_from_config
from offshore_ocp.io.config import ConfigError, parse_config
from offshore_ocp.motion.irregular import response_std

SEA = dict(hs_m=2.0, tp_s=9.0, heading_deg=180.0)       # head sea: the vessel pitches


def _problem(changes=None, **operability_keys):
    block = {"hs_m": [1.0, 2.0], "tp_s": [8.0, 10.0], "controllers": ["passive", "active"],
             "criteria": {"delta_U_F_kN": {"max": 300.0}}, **operability_keys}
    return problem_data("reel_lay.yaml", operability=block, **(changes or {}))


@pytest.fixture(scope="module")
def short_cfg():
    return parse_config(_problem(duration_s=30.0))


@pytest.fixture(scope="module")
def sea_cfg():
    # 10 Hz keeps a 400 s record at 4000 controller periods (the compiled loop builds in
    # about a second); the passive brake has no controller to slow down
    return parse_config(_problem({"controller.rate_hz": 10.0}, duration_s=400.0))


@pytest.fixture(scope="module")
def seeds_batch(sea_cfg):
    cases = [Case("passive", SEA["heading_deg"], SEA["tp_s"], SEA["hs_m"], seed) for seed in range(1, 6)]
    return cases, operability.run_cases(sea_cfg, cases)


def test_one_component_is_the_harmonic_swaying(short_cfg):
    # two methods: the harmonic model (K = 0, psi = A r sin(2 pi t / T)) and the K-component
    # model with A = 0 and one component A sin(2 pi t / T + 0); they differ only in rounding
    harmonic = loop_from_config(short_cfg, t_end=30.0)
    for mode, knowledge in (("passive", None), ("active", knowledge_from_config(short_cfg))):
        reference = harmonic.run(mode, [(4.0, 8.0)], knowledge)[0].metrics
        case = operability.run_seas(short_cfg, mode, [SwayingComponents.harmonic(4.0, 8.0)], 30.0)[0]
        for name in ("delta_U_F_kN", "delta_omega_E_pct", "peak_power_kW", "peak_moment_kNm",
                     "tension_rms_deviation_kN", "tension_min_kN", "tension_max_kN"):
            assert case[name] == pytest.approx(reference[name], rel=1e-6, abs=1e-9), (mode, name)
    assert reference["peak_power_kW"] > 100.0          # the active drive did work


def test_batch_size_does_not_change_a_case(sea_cfg, seeds_batch):
    cases, batch = seeds_batch
    assert all("error" not in outcome for outcome in batch)
    alone = operability.run_cases(sea_cfg, [cases[3]])[0]
    assert alone == batch[3]                            # bit for bit
    assert batch[3] != batch[1]                         # the seeds are different seas


def test_swaying_std_agrees_with_the_spectrum(seeds_batch):
    # pitch RAO x JONSWAP; the record's std after the ramp scatters with the seed: pooled
    # over 5 records of 390 s it has a relative standard deviation of 3 % (numpy draws of
    # 300 seeds), so 10 % is about 3 sigma
    predicted = math.degrees(response_std("pitch", SEA["hs_m"], SEA["tp_s"], SEA["heading_deg"]))
    stds = np.array([outcome["swaying_std_deg"] for outcome in seeds_batch[1]])
    assert math.sqrt(np.mean(stds ** 2)) == pytest.approx(predicted, rel=0.10)
    assert [o["swaying_significant_deg"] for o in seeds_batch[1]] == pytest.approx(2.0 * stds, rel=1e-12)
    # the components themselves carry the spectrum's variance (1 %: RAO interpolation)
    components = pitch_components(SEA["hs_m"], SEA["tp_s"], SEA["heading_deg"], 1, 200)
    assert math.degrees(components.std) == pytest.approx(predicted, rel=0.01)


def test_statistics_are_the_protocols(seeds_batch):
    outcome = seeds_batch[1][0]
    assert tuple(outcome) == operability.STATISTICS
    assert all(isinstance(v, float) and math.isfinite(v) for v in outcome.values())
    assert outcome["min_tension_fraction"] < 1.0 < outcome["max_tension_fraction"]
    assert outcome["tension_min_kN"] / outcome["min_tension_fraction"] == pytest.approx(
        outcome["tension_max_kN"] / outcome["max_tension_fraction"], rel=1e-12)


def test_a_failed_case_is_an_error_and_the_others_come_back(short_cfg):
    good = SwayingComponents.harmonic(2.0, 8.0)
    broken = SwayingComponents([math.nan], [0.7], [0.0])
    outcomes = operability.run_seas(short_cfg, "passive", [good, broken, good], 30.0)
    assert "non-finite" in outcomes[1]["error"] and "\n" not in outcomes[1]["error"]
    assert outcomes[0] == outcomes[2] and "error" not in outcomes[0]
    cases = [Case("passive", 180.0, 9.0, -1.0, 1), Case("passive", 180.0, 9.0, 1.0, 1)]
    drawn = operability.run_cases(short_cfg, cases)
    assert "hs" in drawn[0]["error"] and "error" not in drawn[1]


def test_swaying_sum_derivatives():
    a, w, phi = np.array([0.01, 0.02]), np.array([0.6, 0.9]), np.array([0.3, -1.0])
    t, h = 7.3, 1e-4
    S = lambda s: swaying_sum(s, a, w, phi)[0]
    _, dS, ddS = swaying_sum(t, a, w, phi)
    assert dS == pytest.approx((S(t + h) - S(t - h)) / (2 * h), rel=1e-7)
    assert ddS == pytest.approx((S(t + h) - 2 * S(t) + S(t - h)) / h ** 2, rel=1e-4)


@pytest.mark.parametrize("change, key", [
    ({"controllers": ["passive", "optimal"]}, "operability.controllers"),
    ({"criteria": {"tension_peak_kN": {"max": 2000.0}}}, "operability.criteria.tension_peak_kN"),
])
def test_bad_operability_key_is_refused(change, key):
    with pytest.raises(ConfigError) as err:
        parse_config(_problem(**change), "reel.yaml")
    message = str(err.value)
    assert message.startswith(f"reel.yaml: {key}: ") and "\n" not in message


def test_swaying_sea_keys_are_checked():
    data = _problem({"vessel_swaying.sea": {"n_components": 200, "spreading": 4.0}})
    with pytest.raises(ConfigError, match=r"vessel_swaying\.sea\.spreading: unknown key"):
        parse_config(data)
