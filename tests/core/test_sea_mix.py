"""Mixed irregular seas (offshore_ocp/motion/sea_mix.py): a swell on the wind sea, and a sea
that changes during the run, both still exact sums of sines."""
import math
from pathlib import Path
from types import SimpleNamespace

import casadi as ca
import numpy as np
import pytest
import yaml
from pydantic import ValidationError

from offshore_ocp.analysis.cases import Case, with_sea_state
from offshore_ocp.io.config import parse_config
from offshore_ocp.motion import HarmonicSeries, VesselMotion
from offshore_ocp.motion.harmonic import DOF_NAMES, wrap_phase
from offshore_ocp.motion.irregular import dof_kinematics, irregular_sea
from offshore_ocp.motion.sea_mix import crossfade, crossfade_rate
from offshore_ocp.motion.vessel import vessel_motion
from offshore_ocp.schema.common import SeaStateConfig, VesselConfig

ROOT = Path(__file__).resolve().parents[2]
WIND = {"hs": 2.5, "tp": 9.0, "heading_deg": 150.0, "seed": 7}
SWELL = {"hs": 1.5, "tp": 15.0, "heading_deg": 100.0}
CHANGE = {"hs": 4.0, "tp": 11.0, "duration_s": 300.0}


def problem(**sea):
    return SimpleNamespace(vessel=VesselConfig(sea_state={**WIND, **sea}))


def stream(seed, k):
    """The documented derivation: SeedSequence(seed, spawn_key=(k,)), 1 the swell, 2 the change."""
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(k,)))


def variance(series):
    return float(np.sum(np.square(series.amplitudes)) / 2.0)


def close(actual, expected, rtol=1e-10):
    actual, expected = np.asarray(actual), np.asarray(expected)
    assert np.linalg.norm(actual - expected) <= rtol * np.linalg.norm(expected)


# ------------------------------------------------------------------------ bimodal sea
def test_bimodal_variance_is_the_sum_of_the_two_seas():
    motion = vessel_motion(problem(swell=SWELL))
    wind = irregular_sea(WIND["hs"], WIND["tp"], WIND["heading_deg"], WIND["seed"])
    swell = irregular_sea(SWELL["hs"], SWELL["tp"], SWELL["heading_deg"], stream(WIND["seed"], 1))
    for dof in DOF_NAMES:
        expected = wind.dof_std(dof) ** 2 + swell.dof_std(dof) ** 2
        assert getattr(motion, dof).offset == 0.0
        assert variance(getattr(motion, dof)) == pytest.approx(expected, rel=1e-12, abs=0.0)


def test_swell_defaults_to_the_wind_heading_and_its_own_phases():
    motion = vessel_motion(problem(swell={"hs": 1.0, "tp": 14.0}))
    wind = irregular_sea(WIND["hs"], WIND["tp"], WIND["heading_deg"], WIND["seed"]).motion
    swell = irregular_sea(1.0, 14.0, WIND["heading_deg"], stream(WIND["seed"], 1)).motion
    for dof in DOF_NAMES:
        mine, w, s = getattr(motion, dof), getattr(wind, dof), getattr(swell, dof)
        assert mine.amplitudes == w.amplitudes + s.amplitudes
        assert mine.omegas == w.omegas + s.omegas
        assert mine.phases == w.phases + s.phases


# ------------------------------------------------------------------------ crossfade
@pytest.fixture(scope="module")
def seas():
    """(mixed motion, A, B, W) of the changing sea."""
    mixed = vessel_motion(problem(change=CHANGE))
    a = irregular_sea(WIND["hs"], WIND["tp"], WIND["heading_deg"], WIND["seed"]).motion
    b = irregular_sea(CHANGE["hs"], CHANGE["tp"], WIND["heading_deg"], stream(WIND["seed"], 2)).motion
    return mixed, a, b, crossfade_rate(CHANGE["duration_s"])


def product_rule(a, b, rate, t):
    """(q, q', q'') of cos(W t) a(t) + sin(W t) b(t) from a's and b's exact derivatives."""
    qa, qb = dof_kinematics(a, t), dof_kinematics(b, t)
    c, s = np.cos(rate * t), np.sin(rate * t)
    q = c * qa[0] + s * qb[0]
    qd = c * qa[1] - rate * s * qa[0] + s * qb[1] + rate * c * qb[0]
    qdd = (c * qa[2] - 2 * rate * s * qa[1] - rate**2 * c * qa[0]
           + s * qb[2] + 2 * rate * c * qb[1] - rate**2 * s * qb[0])
    return q, qd, qdd


def test_crossfade_is_a_at_zero_and_b_at_the_end(seas):
    """The values are A's and B's; the rates carry the weights' own: at t = 0, q' = A' + W B and
    q'' = A'' - W^2 A + 2 W B'; at t = T_c, q' = B' - W A and q'' = B'' - W^2 B - 2 W A'."""
    mixed, a, b, rate = seas
    for t, (first, second) in ((0.0, (a, b)), (CHANGE["duration_s"], (b, a))):
        sign = 1.0 if t == 0.0 else -1.0
        (q, qd, qdd), (p, pd, pdd), (r, rd, _) = (dof_kinematics(m, [t]) for m in (mixed, first, second))
        close(q, p)
        close(qd, pd + sign * rate * r)
        close(qdd, pdd - rate**2 * p + 2 * sign * rate * rd)


def test_crossfade_follows_the_product_rule_at_random_times(seas):
    mixed, a, b, rate = seas
    t = np.random.default_rng(0).uniform(-60.0, 1.5 * CHANGE["duration_s"], 25)
    for got, expected in zip(dof_kinematics(mixed, t), product_rule(a, b, rate, t)):
        close(got, expected)


def test_crossfade_local_variance_is_energy_preserving(seas):
    mixed, a, b, rate = seas
    # the series' variance over a window much longer than 1/W is the mean of cos^2 A + sin^2 B
    assert all(w > 0 for d in DOF_NAMES for w in getattr(mixed, d).omegas)
    for dof in ("heave", "pitch"):
        expected = (variance(getattr(a, dof)) + variance(getattr(b, dof))) / 2
        assert variance(getattr(mixed, dof)) == pytest.approx(expected, rel=1e-12)


def test_crossfade_symbolic_matches_numeric(seas):
    mixed = seas[0]
    t = ca.SX.sym("t")
    q = ca.vertcat(*mixed.dof(t))
    f = ca.Function("f", [t], [q, ca.jacobian(q, t)])
    times = np.array([-5.0, 0.0, 123.4, CHANGE["duration_s"]])
    q_num, qd_num, _ = dof_kinematics(mixed, times)
    for k, tk in enumerate(times):
        value, rate = (np.asarray(v).ravel() for v in f(tk))
        close(value, q_num[:, k], 1e-12)
        close(rate, qd_num[:, k], 1e-12)


def test_crossfade_of_offsets_and_slow_terms_is_exact():
    duration = 2.0
    rate = crossfade_rate(duration)
    a = VesselMotion(heave=HarmonicSeries(0.3, (1.0, 0.5, 0.2), (0.2, 2.0, rate), (0.1, -1.0, 2.0)))
    b = VesselMotion(heave=HarmonicSeries(-0.2, (0.7,), (0.5,), (0.4,)), roll=HarmonicSeries(0.01))
    mixed = crossfade(a, b, duration)
    assert all(w > 0 for d in DOF_NAMES for w in getattr(mixed, d).omegas)    # w - W < 0 flipped, = 0 an offset
    t = np.linspace(-3.0, 7.0, 41)
    for got, expected in zip(dof_kinematics(mixed, t), product_rule(a, b, rate, t)):
        close(got, expected, 1e-12)


# ------------------------------------------------------------------------ the schema
@pytest.mark.parametrize("sea", [{"swell": {**SWELL, "hs": -1.0}}, {"swell": {**SWELL, "hs": 25.0}},
                                 {"swell": {**SWELL, "tp": 1.0}}, {"change": {**CHANGE, "duration_s": 0.0}},
                                 {"change": {**CHANGE, "duration_s": -5.0}}, {"change": {**CHANGE, "tp": 40.0}}])
def test_bad_values_are_refused(sea):
    with pytest.raises(ValidationError):
        SeaStateConfig(**WIND, **sea)


def test_swell_and_change_together_are_refused():
    with pytest.raises(ValidationError, match="swell and change: give one of them, not both"):
        SeaStateConfig(**WIND, swell=SWELL, change=CHANGE)


def operability_file(**sea):
    data = yaml.safe_load((ROOT / "problems" / "aframe_operability.yaml").read_text())
    data["vessel"] = {"sea_state": {**WIND, **sea}}
    return data


def test_operability_refuses_a_changing_sea():
    with pytest.raises(ValueError, match=r"vessel\.sea_state\.change: an operability study"):
        parse_config(operability_file(change=CHANGE))
    cfg = parse_config(operability_file())
    sea = cfg.vessel.sea_state.model_copy(update={"change": SeaStateConfig(**WIND, change=CHANGE).change})
    changing = cfg.model_copy(update={"vessel": cfg.vessel.model_copy(update={"sea_state": sea})})
    with pytest.raises(ValueError, match=r"vessel\.sea_state\.change"):
        with_sea_state(changing, Case("idle", 180.0, 10.0, 2.0, 3), 30.0)


def test_operability_keeps_the_swell_on_every_case():
    cfg = parse_config(operability_file(swell={"hs": 1.0, "tp": 14.0}))
    case = with_sea_state(cfg, Case("idle", 120.0, 10.0, 2.0, 3), 30.0)
    sea = case.vessel.sea_state
    assert (sea.hs, sea.tp, sea.heading_deg, sea.seed) == (2.0, 10.0, 120.0, 3)
    assert sea.swell == cfg.vessel.sea_state.swell
    heave = vessel_motion(case).heave
    swell = irregular_sea(1.0, 14.0, 120.0, stream(3, 1)).motion.heave
    assert heave.omegas[-len(swell.omegas):] == swell.omegas
    assert heave.phases[-len(swell.phases):] == swell.phases
    assert math.isclose(variance(heave), variance(irregular_sea(2.0, 10.0, 120.0, 3).motion.heave)
                        + variance(swell), rel_tol=1e-12)


def test_a_wrapped_phase_is_the_same_sine_within_pi():
    phase = np.linspace(-20.0, 20.0, 401)
    wrapped = wrap_phase(phase)
    assert np.all(np.abs(wrapped) <= np.pi)
    np.testing.assert_allclose(np.sin(wrapped), np.sin(phase), atol=1e-14)
    np.testing.assert_allclose(np.cos(wrapped), np.cos(phase), atol=1e-14)
