"""The A-frame's operability cases: the batched compiled loops against ocp simulate's run."""
import math

import pytest
from conftest import problem_data

from offshore_ocp.analysis.cases import Case
from offshore_ocp.devices.aframe import operability
from offshore_ocp.io.config import ConfigError, parse_config

BLOCK = {"hs_m": [1.0, 2.0], "tp_s": [8.0], "controllers": ["idle", "pid", "mpc"], "duration_s": 60.0,
         "criteria": {"load_heave_std_m": {"max": 0.05}}}


def config(**block):
    return parse_config(problem_data("aframe_mpc.yaml", operability={**BLOCK, **block}))


@pytest.mark.parametrize("controller", ["idle", "pid"])
def test_the_compiled_loop_is_the_python_loop(controller):
    """The same law, plant, sea and noise: the case in a mapped batch, its statistics taken
    from the samples, gives those of ocp simulate's run on the fine grid."""
    cfg = config()
    case = Case(controller, 150.0, 9.0, 2.5, 3)
    compiled = operability.run_cases(cfg, [case])[0]
    reference, _ = operability.python_loop_case(cfg, case)
    for name in operability.STATISTICS:
        a, b = compiled[name], reference[name]
        assert a == pytest.approx(b, rel=1e-9, abs=1e-9 * max(1.0, abs(b))), name


def test_a_case_does_not_depend_on_its_batch():
    cfg = config()
    cases = [Case("pid", 180.0, t, h, s) for t, h, s in ((7.0, 1.5, 1), (9.0, 2.5, 2), (11.0, 3.0, 1))]
    alone = operability.run_cases(cfg, cases[1:2])[0]
    together = operability.run_cases(cfg, cases)[1]
    assert {k: alone[k] for k in operability.STATISTICS} == {k: together[k] for k in operability.STATISTICS}
    assert set(alone) == set(operability.STATISTICS) | {"run_time_s"}


def test_the_compensator_beats_the_idle_drum_and_tension_stays_near_static():
    cfg = config()
    idle, pid = (operability.run_cases(cfg, [Case(c, 180.0, 9.0, 2.0, 1)])[0] for c in ("idle", "pid"))
    assert pid["efficiency_pct"] > 80.0 > idle["efficiency_pct"]
    assert abs(idle["efficiency_pct"]) < 15.0                  # the load follows the pulley
    static = 1.1 * 1.0e5 * 9.81 / 1e3                           # the plant's load, kN
    assert idle["static_rope_tension_kN"] == pytest.approx(static, rel=1e-12)
    for s in (idle, pid):
        assert 0.5 < s["min_rope_tension_fraction"] <= 1.0 <= s["max_rope_tension_fraction"] < 1.6
        assert s["load_heave_significant_m"] == pytest.approx(2 * s["load_heave_std_m"], rel=1e-12)
        n = cfg.operability.mpm_duration_s / s["load_heave_tz_s"]
        assert s["load_heave_mpm_m"] == pytest.approx(s["load_heave_std_m"] * math.sqrt(2 * math.log(n)))
    assert idle["peak_rope_speed_m_s"] == 0.0 < pid["peak_rope_speed_m_s"] <= 2.5


@pytest.mark.parametrize("block, key", [
    ({"controllers": ["idle", "lqr"]}, "operability.controllers"),
    ({"criteria": {"heave_rms": {"max": 1.0}}}, "operability.criteria.heave_rms"),
    ({"criteria": {"load_heave_std_m": {}}}, "operability.criteria.load_heave_std_m"),
    ({"hs_m": [2.0, 1.0]}, "operability.hs_m"),
    ({"hs_m": [1.0, float("nan")]}, "operability.hs_m"),
    ({"tp_s": [1.0]}, "operability.tp_s"),
    ({"seeds": [1, 1]}, "operability.seeds"),
    ({"search": "golden"}, "operability.search"),
    ({"alpha_factor": 1.5}, "operability.alpha_factor"),
    ({"duration_s": True}, "operability.duration_s"),
    ({"hs_m": [1.0], "typo": 1}, "operability.typo"),
    ({"duration_s": 60.05}, "operability.duration_s"),
    ({"duration_s": 10.0}, "operability.duration_s"),
])
def test_bad_operability_keys_are_refused_naming_the_key(block, key):
    with pytest.raises(ConfigError) as err:
        config(**block)
    message = str(err.value)
    assert "\n" not in message and key in message, message
