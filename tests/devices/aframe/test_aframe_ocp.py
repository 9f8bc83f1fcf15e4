"""The A-frame heave-compensation OCP end to end: the document's claims and our checks."""
import numpy as np
import pytest
from conftest import PROBLEMS, problem_data

from offshore_ocp import load_problem
from offshore_ocp.analysis.statistics import half_peak_to_peak
from offshore_ocp.devices import build_problem
from offshore_ocp.devices.aframe.problem import summary
from offshore_ocp.io.config import parse_config


def problem(data, method="ipopt"):
    return build_problem(parse_config(data), method=method)


@pytest.fixture(scope="module")
def limited():
    ocp = load_problem(PROBLEMS / "aframe_heave.yaml")
    return ocp, ocp.solve("ipopt"), ocp.simulate()


def test_idle_drum_load_moves_about_2m(limited):
    ocp, _, idle = limited
    # the document: "amplitude of load oscillations ... 2 m"; the heave is 2 m at 12 s,
    # far below the rope-load resonance (3.9 rad/s), so the load follows it within ~2%
    amplitude = half_peak_to_peak(idle.t, idle.y["load_z"], ocp.horizon)
    assert amplitude == pytest.approx(2.0, abs=0.1)


def test_omega1_cuts_load_amplitude_below_1mm_within_limits(limited):
    ocp, res, idle = limited
    assert res.success, res.stats["status"]
    s = summary(ocp, res, idle)
    assert s["residual_amplitude_m"] < 1e-3                       # the target, 30-60 s
    assert s["residual_amplitude_m"] < 1e-3 * s["idle_amplitude_m"]
    # drive limits: rope speed 2 m/s, rope acceleration 1 m/s^2, no slack, drum at rest at t = 0
    assert s["peak_rope_speed_m_s"] <= 2.0 + 1e-6
    assert s["peak_rope_acceleration_m_s2"] <= 1.0 + 1e-6
    assert s["min_rope_tension_N"] >= -1e-3
    assert res.x["drum_speed"][0] == 0.0
    assert res.stats["max_violation"] < 1e-6
    # the limits bind in the first seconds: the acceleration sits on its bound
    assert np.isclose(np.abs(res.y["rope_acceleration"]).max(), 1.0, atol=1e-6)


def test_unlimited_problem_reaches_near_zero_residual():
    ocp = load_problem(PROBLEMS / "aframe_heave_unlimited.yaml")
    res = ocp.solve("ipopt")
    s = summary(ocp, res, ocp.simulate())
    assert s["residual_amplitude_m"] < 1e-4
    assert s["omega1_m2s"] < 1e-6 * s["idle_omega1_m2s"]
    # the drum pays out what the pulley heaves: the drive is the heave, within 1%
    heave_speed = 2.0 * 2 * np.pi / 12
    assert s["peak_rope_speed_m_s"] == pytest.approx(heave_speed, rel=0.01)


def test_multiple_and_single_shooting_reach_the_same_spline_optimum():
    data = problem_data("aframe_heave_unlimited.yaml")
    data["horizon_s"] = 24.0
    data["drive"] = {"kind": "spline", "spline": {"nodes": 9}}      # knots every 3 s
    ocp = problem(data)
    ms = ocp.solve("ipopt", options={"ipopt.tol": 1e-12})
    ss = ocp.solve("nelder-mead", max_evaluations=20000)
    assert ms.success and ss.stats["converged"]
    # the same parametrisation, the same integrator: the optima agree to the NM tolerance
    assert ss.objective == pytest.approx(ms.objective, rel=1e-6)
    np.testing.assert_allclose(ss.theta, ms.theta, atol=1e-4)
    # and the trajectories too
    np.testing.assert_allclose(ss.y["load_z"], ms.y["load_z"], atol=1e-5)


def test_slack_rope_constraint_holds_when_resimulated_finer():
    data = problem_data("aframe_heave.yaml")
    data["horizon_s"] = 20.0
    data["limits"]["min_rope_tension"] = 8.0e5                     # 82% of the static 981 kN
    ocp = problem(data)
    res = ocp.solve("ipopt")
    assert res.success
    idle = ocp.simulate()
    assert idle.y["rope_tension_raw"].min() < 6e5                  # idle: the bound would be violated
    assert res.y["rope_tension_raw"].min() >= 8.0e5 - 1.0            # binds in the solution
    assert res.y["rope_tension_raw"].min() < 8.0e5 + 5e3
    fine = ocp.simulate(res.theta, steps=20)                         # 10x finer RK4 step
    # between the enforcement points the tension may dip a little: < 0.2% of m g
    assert fine.y["rope_tension_raw"].min() >= 8.0e5 - 2e3
    assert np.all(fine.y["rope_tension"] > 0.0)
    np.testing.assert_allclose(fine.y["load_z"][::10], res.y["load_z"], atol=1e-4)


def test_user_term_added_to_loaded_problem():
    base = load_problem(PROBLEMS / "aframe_heave_unlimited.yaml")
    plain = base.solve("ipopt")
    prob = load_problem(PROBLEMS / "aframe_heave_unlimited.yaml")
    weight = 1e-3
    prob.minimize_integral(weight * prob.u["drum_acceleration"] ** 2, name="smooth_drive")
    res = prob.solve("ipopt")
    assert res.success

    def effort(r):
        return np.trapezoid(r.u["drum_acceleration"] ** 2, r.t)
    # the new term trades load motion for a gentler drive
    assert effort(res) < effort(plain)
    assert res.objective > plain.objective
    s = summary(prob, res, prob.simulate())
    assert s["residual_amplitude_m"] < 0.01


def test_omega2_objective_with_regularisation():
    data = problem_data("aframe_heave_unlimited.yaml")
    data["horizon_s"] = 24.0
    data["objective"] = {"kind": "omega2", "omega1_weight_in_omega2": 1.0}
    ocp = problem(data)
    res = ocp.solve("ipopt")
    assert res.success
    idle = ocp.simulate()
    s = summary(ocp, res, idle)
    assert s["omega2_m"] < 1e-3 * s["idle_omega2_m"]
    # the objective is the epigraph value plus the small Omega1 term
    # (interior point: the epigraph variable sits above the peak by about the barrier, <1e-5)
    assert res.objective == pytest.approx(s["omega2_m"] + 1.0 * s["omega1_m2s"], rel=1e-3, abs=1e-5)


@pytest.mark.slow
def test_omega2_with_limits_keeps_the_unavoidable_peak_and_cleans_the_rest():
    # drum at rest at t = 0 and 1 m/s^2: the first heave peak cannot be removed; Omega2
    # minimises it, the Omega1 term then removes the residual after it
    ocp = problem({**problem_data("aframe_heave.yaml"), "objective": {"kind": "omega2"}})
    res = ocp.solve("ipopt")
    omega1_res = problem(problem_data("aframe_heave.yaml")).solve("ipopt")
    s = summary(ocp, res, ocp.simulate())
    assert res.success
    e1 = np.abs(omega1_res.y["load_z"] + 300.0).max()
    assert s["omega2_m"] <= e1 + 1e-6            # the peak is no worse than Omega1's peak
    assert s["residual_amplitude_m"] < 1e-3


def test_harmonic_drive_multiple_shooting_matches_nelder_mead():
    data = problem_data("aframe_heave_unlimited.yaml")
    data["horizon_s"] = 24.0
    data["drive"] = {"kind": "harmonic", "harmonic": {"harmonics": 2}}
    ocp = problem(data)
    ss = ocp.solve("nelder-mead", max_evaluations=20000)
    ms = ocp.solve("ipopt", initial_guess=ss.theta, options={"ipopt.tol": 1e-12})
    assert ms.success
    # started from the Nelder-Mead point, IPOPT can only improve on it; Nelder-Mead stops
    # short of the stationary point on this 6-parameter problem (measured: 7% above it)
    assert ms.objective <= ss.objective * (1 + 1e-9)
    assert ms.objective == pytest.approx(ss.objective, rel=0.15)
    assert ms.objective < 1e-5 * ocp.simulate().objective


def test_replay_reproduces_a_solution_with_a_free_initial_state():
    # the unlimited file leaves the drum's initial speed to the optimiser
    ocp = load_problem(PROBLEMS / "aframe_heave_unlimited.yaml")
    res = ocp.solve("ipopt")
    assert abs(res.x["drum_speed"][0]) > 0.5                  # it does use that freedom
    again = ocp.replay(res)
    np.testing.assert_allclose(again.y["load_z"], res.y["load_z"], atol=1e-6)
    assert again.objective == pytest.approx(res.objective, rel=1e-3, abs=1e-9)
