"""The jib crane's operability cases: the compiled loops (idle, the feedforward + PID)
against the stepped runs of ``ocp simulate``, batches, the statistics' names, and the
operability block refused by name."""
import math

import numpy as np
import pytest
from conftest import problem_data

from offshore_ocp.analysis.cases import Case
from offshore_ocp.devices import REGISTRY
from offshore_ocp.devices.jib_crane import operability
from offshore_ocp.devices.jib_crane.operability_names import COMPILED, CONTROLLERS, STATISTICS
from offshore_ocp.io.config import ConfigError, parse_config

# Both runs evaluate the same law in the same period Function; ocp simulate's outputs are
# evaluated afterwards on the fine grid, the compiled loop's inside the period, which may
# round differently in the last bit: the bound leaves six orders of room.
RTOL = 1e-9
OPERABILITY = {"hs_m": [2.5], "tp_s": [9.0], "headings_deg": [150.0], "controllers": ["idle", "pid"],
               "criteria": {"rms_load_error_3d_m": {"max": 0.05}}, "duration_s": 40.0}
# drive limits that bind (rates, accelerations, the element braked before 3 deg), a
# derivative on the horizontal loops, the z low-pass and a two-period delay
STRESSED = {"limits.rope_speed": 0.25, "limits.rope_acceleration": 0.5, "limits.element_angle_deg": 3.0,
            "limits.element_rate_deg_s": 2.0, "limits.element_acceleration_deg_s2": 3.0,
            "closed_loop.delay_s": 0.2, "closed_loop.pid.horizontal_kd": 0.3,
            "closed_loop.pid.z_filter_rad_s": 4.0}


def config(operability_block=None, **changes):
    data = problem_data("jib_crane_mpc.yaml", **changes)
    data["operability"] = {**OPERABILITY, **(operability_block or {})}
    return parse_config(data)


def assert_same(compiled, python):
    assert tuple(k for k in compiled if k != "run_time_s") == STATISTICS
    for key in STATISTICS:
        assert compiled[key] == pytest.approx(python[key], rel=RTOL, abs=1e-12), key


def test_the_device_offers_operability():
    assert "operability" in REGISTRY["jib_crane"].verbs
    assert REGISTRY["jib_crane"].module("operability").run_cases is operability.run_cases
    assert set(COMPILED) <= set(CONTROLLERS) == {"idle", "pid", "mpc"}


def test_compiled_idle_equals_the_python_loop():
    cfg = config(**{"closed_loop.settle_s": 10.0}, operability_block={"duration_s": 30.0})
    case = Case("idle", 150.0, 9.0, 2.5, 1)
    python, _ = operability.python_loop_case(cfg, case)
    (compiled,) = operability.run_cases(cfg, [case])
    assert_same(compiled, python)
    assert python["rms_load_error_3d_m"] > 0.1 and python["peak_rope_speed_m_s"] == 0.0
    static = 1.1 * 1.0e4 * 9.81 / 1e3                   # the plant's load (load_mass_factor 1.1), kN
    assert python["static_rope_tension_kN"] == pytest.approx(static, rel=1e-12)
    assert python["min_rope_tension_fraction"] < 1.0 < python["max_rope_tension_fraction"]
    assert python["load_heave_significant_m"] == 2 * python["load_heave_std_m"]
    axes = [python[f"rms_load_error_{a}_m"] for a in "xyz"]
    assert python["rms_load_error_3d_m"] == pytest.approx(math.hypot(*axes), rel=1e-12)
    assert python["max_load_error_m"] > python["rms_load_error_3d_m"]


@pytest.mark.parametrize("changes", [{}, STRESSED], ids=["file", "limits-bind"])
def test_compiled_pid_equals_the_python_pid(changes):
    cfg = config(**changes)
    case = Case("pid", 150.0, 9.0, 4.0, 3)
    python, y = operability.python_loop_case(cfg, case)
    (compiled,) = operability.run_cases(cfg, [case])
    assert_same(compiled, python)
    if changes:         # the limiter's branches were taken
        assert python["time_at_limits_s"] > 1.0
        assert python["peak_element_angle_rad"] == pytest.approx(math.radians(3.0), rel=0.05)
    else:               # the file's gains hold the load: a tenth of the idle drives' error
        (idle,) = operability.run_cases(cfg, [Case("idle", 150.0, 9.0, 4.0, 3)])
        assert python["rms_load_error_3d_m"] < 0.1 * idle["rms_load_error_3d_m"]
        assert python["time_at_limits_s"] == 0.0


def test_a_case_gives_the_same_numbers_in_any_batch():
    cfg = config(operability_block={"duration_s": 30.0}, **{"closed_loop.settle_s": 10.0})
    case = Case("pid", 150.0, 9.0, 2.5, 2)
    (alone,) = operability.run_cases(cfg, [case])
    batch = operability.run_cases(cfg, [Case("pid", 150.0, 9.0, 3.5, 1), case, Case("pid", 150.0, 9.0, 1.0, 4)])
    stats = (lambda r: {k: r[k] for k in STATISTICS})
    assert stats(batch[1]) == stats(alone)                 # bit for bit
    assert stats(batch[0]) != stats(alone) and stats(batch[2]) != stats(alone)
    assert batch[0]["rms_load_error_3d_m"] > alone["rms_load_error_3d_m"] > batch[2]["rms_load_error_3d_m"]


@pytest.mark.slow
def test_mpc_cases_give_every_statistic():
    cfg = config(operability_block={"controllers": ["mpc"], "duration_s": 30.0}, **{"closed_loop.settle_s": 10.0})
    (result,) = operability.run_cases(cfg, [Case("mpc", 150.0, 9.0, 2.5, 1)])
    assert set(result) - {"run_time_s"} == set(STATISTICS)
    assert all(isinstance(result[k], float) for k in STATISTICS)
    assert result["rms_load_error_3d_m"] < 0.05 and result["min_rope_tension_fraction"] > 0.5


@pytest.mark.parametrize("block, key", [
    ({"controllers": ["idle", "lqr"]}, "operability.controllers: 'lqr' is not one of idle, pid, mpc"),
    ({"criteria": {"efficiency_pct": {"min": 90}}}, "operability.criteria.efficiency_pct: not a statistic"),
    ({"duration_s": 40.05}, "operability.duration_s: 40.05 s is not a whole number of periods"),
    ({"duration_s": 15.0}, "operability.duration_s: must be longer than closed_loop.settle_s"),
])
def test_the_operability_block_is_refused_by_name(block, key):
    with pytest.raises(ConfigError) as err:
        config(operability_block=block)
    assert key in str(err.value) and len(str(err.value).splitlines()) == 1


def test_operability_needs_the_drive_limits():
    with pytest.raises(ConfigError, match="limits.element_rate_deg_s: ocp operability needs the drive limit"):
        config(**{"limits.element_rate_deg_s": None})
    data = problem_data("jib_crane_mpc.yaml", **{"limits.element_rate_deg_s": None})
    assert parse_config(data).operability is None          # without the block the file stands


def test_the_statistics_are_at_the_controller_samples():
    cfg = config(operability_block={"duration_s": 30.0}, **{"closed_loop.settle_s": 10.0})
    _, y = operability.python_loop_case(cfg, Case("pid", 150.0, 9.0, 2.5, 1))
    assert {v.size for v in y.values()} == {300}
    assert np.all(np.isfinite(y["load_z"]))
