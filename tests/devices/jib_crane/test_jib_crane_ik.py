"""Jib crane stabilisation, section 10.3: idle goal, quasi-static IK (10.53)-(10.56), Fourier
initial approximations (10.67)-(10.71) and Nelder-Mead on pseudo-harmonic drives (10.60)."""
import casadi as ca
import numpy as np
import pytest
from conftest import PROBLEMS

from offshore_ocp import HarmonicDrive, Ocp
from offshore_ocp.devices.jib_crane.ik import (
    DRIVE_ANGLES,
    IkDriveFunctions,
    InverseKinematicsError,
    ik_drive_functions,
    ik_start,
    ik_warm_start,
    quasi_static_drive_functions,
    simulate_ik,
)
from offshore_ocp.devices.jib_crane.ik_fourier import fourier_fits, harmonic_box, set_harmonic_drive_functions
from offshore_ocp.devices.jib_crane.model import JibCraneParameters, jib_crane_model, point_D
from offshore_ocp.devices.jib_crane.problem import JibCraneSetup
from offshore_ocp.io.config import load_config
from offshore_ocp.motion import HarmonicSeries, VesselMotion
from offshore_ocp.motion.vessel import vessel_motion as motion_of_file

DOC_IDLE = {20.0: 47.07, 60.0: 142.10}


def vessel_motion():
    """Deck motion (10.57) as the reference problem file gives it (angles in degrees there)."""
    return motion_of_file(load_config(PROBLEMS / "jib_crane_aux.yaml"))


@pytest.fixture(scope="module")
def crane():
    params, motion = JibCraneParameters(), vessel_motion()
    return params, motion, jib_crane_model(params, motion)


def make_ocp(model, horizon):
    ocp = Ocp(model, horizon=horizon, intervals=int(round(horizon / 0.05)), steps_per_interval=2)
    ocp.minimize_integral(ocp.y["goal_integrand"])
    return ocp


@pytest.fixture(scope="module")
def ik20(crane):
    params, motion, _ = crane
    return IkDriveFunctions.solve(params, motion, 20.0, dt=0.025)


@pytest.fixture(scope="module")
def idle20(crane):
    return make_ocp(crane[2], 20.0).simulate().objective


@pytest.fixture(scope="module")
def fits(crane):
    params, motion, _ = crane
    return {n: fourier_fits(params, motion, n) for n in (2, 4)}


# ---- idle drives --------------------------------------------------------------------------
@pytest.mark.parametrize("horizon", [20.0, 60.0])
def test_idle_goal_close_to_the_document(crane, horizon):
    """47.41 / 142.14 against 47.07 / 142.10. 2 %: the idle goal hangs on the horizontal drag,
    which the document does not give (ours is an assumption; half of it gives +22 %), while
    the simulator's step and the geometry are converged / fixed (halving the step changes
    the goal by 1e-8)."""
    goal = make_ocp(crane[2], horizon).simulate().objective
    assert goal == pytest.approx(DOC_IDLE[horizon], rel=0.02)


# ---- quasi-static inverse kinematics -------------------------------------------------------
def test_ik_residual_and_point_D_over_the_load(crane, ik20):
    params, motion, model = crane
    s = ik20.samples
    assert s["t"].size == 801
    assert s["residual"].max() < 1e-8
    assert s["newton_iterations"].max() <= 5
    # the IK starts where the model's rest geometry is: all drives at zero at t = 0
    assert abs(s["drum_angle"][0]) < 1e-9 and abs(s["theta"][0]) < 1e-9 and abs(s["gamma"][0]) < 1e-9
    t, th, ga = ca.SX.sym("t"), ca.SX.sym("th"), ca.SX.sym("ga")
    rD = ca.Function("rD", [t, th, ga], [point_D(params, motion, t, th, ga)]).map(s["t"].size)
    D = np.asarray(rD(s["t"].reshape(1, -1), s["theta"].reshape(1, -1), s["gamma"].reshape(1, -1)))
    r_L0 = model.rest.r_L0
    assert np.abs(D[0] - r_L0[0]).max() < 1e-8
    assert np.abs(D[1] - r_L0[1]).max() < 1e-8
    assert np.all(D[2] > r_L0[2] + 20.0)
    # static tension = the weight: the rope carries the load alone
    np.testing.assert_allclose(s["tension"], params.load_mass * params.gravity, rtol=1e-9)


def test_ik_is_periodic_and_splines_match_exact_rates(crane, ik20):
    params, motion, _ = crane
    T = 2 * np.pi / 0.52
    t = np.linspace(0.0, 3.0, 7)
    a = quasi_static_drive_functions(params, motion, t)
    b = quasi_static_drive_functions(params, motion, t + T)      # from zeros again: same branch
    for name in DRIVE_ANGLES:
        np.testing.assert_allclose(a[name], b[name], atol=1e-10)
    s = ik20.samples
    for name, rate, tol in (("drum_angle", "drum_speed", 1e-4), ("theta", "theta_rate", 1e-5),
                            ("gamma", "gamma_rate", 1e-5)):
        assert np.abs(ik20.rate(name, s["t"]) - s[rate]).max() < tol


def test_newton_failure_is_reported(crane):
    params, motion, _ = crane
    with pytest.raises(InverseKinematicsError, match="did not converge"):
        quasi_static_drive_functions(params, motion, [0.0, 4.0], max_iterations=1)


def test_piecewise_constant_layout_and_start_rates(crane, ik20):
    ocp = make_ocp(crane[2], 20.0)
    theta = ik20.piecewise_constant(ocp)             # x0 rates 0: the first interval spins up
    N = ocp.intervals
    assert theta.size == 3 * N
    layout = [name for name, _, _ in ocp.decision_layout()]
    assert layout == ["drum_acceleration", "theta_acceleration", "gamma_acceleration"]
    grid = ocp.grid
    drum = theta[:N]
    assert drum[0] == pytest.approx(ik20.rate("drum_angle", grid[1]) / 0.05)
    np.testing.assert_allclose(drum[1:], np.diff(ik20.rate("drum_angle", grid))[1:] / 0.05)
    warm = ik20.warm_start(ocp)                     # rates from the spline: no spin-up
    assert ocp.x0[ocp.x.index("drum_speed")] == pytest.approx(ik20.rate("drum_angle", 0.0))
    np.testing.assert_allclose(warm[:N], np.diff(ik20.rate("drum_angle", grid)) / 0.05)


def test_ik_drive_cuts_the_goal(crane, ik20, idle20):
    """Measured: 4.2e-7 against 47.41 (x1.1e8); the rest is the piecewise-constant drive's
    discretisation error (x14 less on intervals half as long). Threshold x1e6, far above 50."""
    ocp = make_ocp(crane[2], 20.0)
    r = ik20.simulate(ocp)
    assert idle20 / r.objective > 1e6
    r_L0 = crane[2].rest.r_L0
    for i, c in enumerate("xyz"):
        assert np.abs(r.y[f"load_{c}"] - r_L0[i]).max() < 2e-3
    # the simulated drive follows the splines at the nodes
    nodes = np.searchsorted(r.t, ocp.grid)
    for name in DRIVE_ANGLES:
        assert np.abs(r.x[name][nodes] - ik20.angle(name, ocp.grid)).max() < 2e-3


# ---- Fourier initial approximations and Nelder-Mead ------------------------------------------
def test_fourier_initial_approximations(crane, fits, idle20):
    """Measured 20 s: n = 2 0.595 (document 0.5796), n = 4 0.00118 (document 0.000571)."""
    goals = {}
    for n, fit in fits.items():
        ocp = make_ocp(crane[2], 20.0)
        theta0 = set_harmonic_drive_functions(ocp, fit)
        assert theta0.size == 3 * (1 + 3 * n)
        X = fit["drum_angle"]["X"]
        np.testing.assert_allclose(X[2::3], 0.52 * np.arange(1, n + 1))
        assert X[0] == pytest.approx(fit["ik"]["drum_angle"].mean())
        goals[n] = ocp.simulate(theta0).objective
    assert goals[2] == pytest.approx(0.5796, rel=0.05)
    assert goals[4] < goals[2] / 100
    assert idle20 / goals[2] > 50


def test_harmonic_box_contains_the_start_and_reaches_the_drive(fits):
    X = fits[4]["theta"]["X"]
    lo, hi = harmonic_box(X, 0.52)
    assert np.all(lo <= X) and np.all(X <= hi)
    np.testing.assert_allclose(hi[3::3] - X[3::3], np.pi / 2)
    assert np.all(lo[1::3] == 0.0)
    # frequency bands of neighbouring harmonics do not overlap
    assert np.all(hi[2:-3:3] < lo[5::3])
    drive = HarmonicDrive(4, 10, order=2, omegas=list(X[2::3]), bounds=(lo, hi))
    b = drive.bounds()
    np.testing.assert_array_equal(b[0], lo)
    np.testing.assert_array_equal(b[1], hi)
    with pytest.raises(ValueError):
        HarmonicDrive(4, 10, order=2, omegas=list(X[2::3]), bounds=(lo[:-1], hi[:-1]))
    with pytest.raises(ValueError):
        HarmonicDrive(4, 10, order=2, omegas=list(X[2::3]), bounds=(hi, lo))


def test_nelder_mead_does_not_increase_the_goal(crane, fits):
    ocp = make_ocp(crane[2], 20.0)
    theta0 = set_harmonic_drive_functions(ocp, fits[2])
    initial = ocp.simulate(theta0).objective
    res = ocp.solve("nelder-mead", max_evaluations=300, initial_guess=theta0)
    assert res.stats["evaluations"] <= 300
    assert res.objective <= initial
    lo = np.concatenate([p.bounds()[0] for _, p, _ in ocp.decision_layout()])
    hi = np.concatenate([p.bounds()[1] for _, p, _ in ocp.decision_layout()])
    assert np.all(res.theta >= lo) and np.all(res.theta <= hi)


# ---- device entry points ----------------------------------------------------------------------
def test_device_entry_points_leave_the_ocp_alone(crane):
    params, motion, model = crane
    ocp = make_ocp(model, 20.0)
    ocp.initial_state(free=("drum_speed", "theta_rate", "gamma_rate"))
    ocp.setup = JibCraneSetup(params, motion)
    x0 = ocp.x0.copy()
    r = simulate_ik(ocp)
    assert r.objective < 1e-5 and r.stats["method"] == "ik"
    np.testing.assert_array_equal(ocp.x0, x0)
    guess = ik_warm_start(ocp)
    assert guess.size == ocp.n_decisions
    np.testing.assert_array_equal(ocp.x0, x0)
    with ik_start(ocp) as g2:
        assert ocp.x0[ocp.x.index("drum_speed")] == pytest.approx(ik_drive_functions(ocp).rate("drum_angle", 0.0))
        assert g2.size == ocp.n_decisions
    np.testing.assert_array_equal(ocp.x0, x0)


def test_base_frequency():
    from offshore_ocp.devices.jib_crane.ik_fourier import base_frequency
    assert base_frequency(vessel_motion()) == pytest.approx(0.52)
    odd = VesselMotion(heave=HarmonicSeries(0.0, (1.0, 0.5), (0.52, 0.78), (0.0, 0.0)))
    with pytest.raises(ValueError, match="multiples"):
        base_frequency(odd)
    with pytest.raises(ValueError):
        base_frequency(VesselMotion())
