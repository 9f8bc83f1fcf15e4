"""Textbook optimal-control problems with closed-form answers, through the public API:
Model.from_casadi -> Ocp -> solve (ipopt multiple shooting / Nelder-Mead single shooting).

Scalar LQR: x' = u, x(0) = x0, min int_0^T (x^2 + u^2) dt. Riccati: P(t) = tanh(T - t),
J* = tanh(T) x0^2, u*(t) = -tanh(T - t) x(t); along the optimum
x*(t) = x0 cosh(T - t)/cosh(T), u*(t) = -x0 sinh(T - t)/cosh(T).
"""
import casadi as ca
import numpy as np
import pytest
from scipy.optimize import brentq

from offshore_ocp import Model, Ocp, SplineDrive
from offshore_ocp.drive_functions import CubicSpline

T = 2.0
J_STAR = np.tanh(T)


@pytest.fixture(scope="module")
def integrator():
    x = ca.SX.sym("x")
    u = ca.SX.sym("u")
    return Model.from_casadi(x, u, u), x, u


def lqr(integrator, N, lower=None):
    model, x, u = integrator
    ocp = Ocp(model, horizon=T, intervals=N)
    ocp.minimize_integral(x**2 + u**2)
    ocp.initial_state([1.0])
    if lower is not None:
        ocp.bound(u, lower, None)
    return ocp


@pytest.fixture(scope="module")
def lqr_solutions(integrator):
    return {N: lqr(integrator, N).solve(method="ipopt") for N in (50, 100, 200)}


def test_model_from_casadi_names(integrator):
    model, _, _ = integrator
    assert model.x.names == ("x",) and model.u.names == ("u",)
    assert model.nx == 1 and model.nu == 1


def test_lqr_objective(lqr_solutions):
    res = lqr_solutions[200]
    assert res.stats["success"] is True
    assert res.stats["status"] == "Solve_Succeeded"
    assert res.stats["iterations"] >= 1
    # piecewise-constant control on h = 0.01: the cost error is O(h^2) ~ 5e-6 here, so
    # 1e-3 relative holds with a wide margin; it is also a lower
    # bound: no discretised control beats the continuous optimum (RK4 error ~ h^4)
    assert res.objective == pytest.approx(J_STAR, rel=1e-3)
    assert res.objective > J_STAR - 1e-9


def test_lqr_objective_converges(lqr_solutions):
    err = {N: lqr_solutions[N].objective - J_STAR for N in lqr_solutions}
    assert all(e > 0 for e in err.values())
    # first order would give 2, second order 4: more than 1.8 excludes first order
    ratios = [err[50] / err[100], err[100] / err[200]]
    assert all(r > 1.8 for r in ratios), ratios
    assert all(r < 4.5 for r in ratios), ratios   # and not implausibly fast


def test_lqr_control_matches_feedback_law(lqr_solutions):
    res = lqr_solutions[200]
    t, x, u = res.t, res.x["x"], res.u["u"]
    assert t[0] == 0.0 and t[-1] == pytest.approx(T)
    assert x[0] == 1.0                               # the fixed initial state
    # with two RK4 steps per interval the odd samples are interval midpoints, where a
    # piecewise-constant optimum matches the continuous one to O(h^2) = 1e-4
    mid = slice(1, None, 2)
    assert np.abs(u[mid] + np.tanh(T - t[mid]) * x[mid]).max() < 1e-4
    assert np.abs(u[mid] + np.sinh(T - t[mid]) / np.cosh(T)).max() < 1e-4
    assert np.abs(x - np.cosh(T - t) / np.cosh(T)).max() < 1e-4
    # the control is piecewise constant: equal on both samples of each interval
    assert np.array_equal(u[0:-1:2], u[1::2])


def test_lqr_with_control_bound(integrator):
    """u >= -0.5 cuts off the start of the optimum (u*(0) = -0.96). The constrained
    optimum saturates on [0, t1] and then follows the Riccati law, switching where
    tanh(T - t1) x(t1) = 0.5 with x(t1) = 1 - t1/2."""
    res = lqr(integrator, 200, lower=-0.5).solve(method="ipopt")
    assert res.stats["success"]
    u = res.u["u"]
    assert u.min() >= -0.5 - 1e-8                    # ipopt's bound tolerance
    assert np.mean(np.isclose(u, -0.5, atol=1e-6)) > 0.3   # active for ~40 % of the horizon
    assert res.objective > J_STAR + 0.05
    t1 = brentq(lambda s: np.tanh(T - s) * (1 - 0.5 * s) - 0.5, 0.0, T)
    x1 = 1 - 0.5 * t1
    J_bound = (t1 - 0.5 * t1**2 + t1**3 / 12) + 0.25 * t1 + np.tanh(T - t1) * x1**2
    # O(h^2) discretisation as above, plus the switch time falling inside an interval
    assert res.objective == pytest.approx(J_bound, rel=1e-4)


def test_terminal_cost(integrator):
    """x' = u, x(0) = 0, min int_0^1 u^2 + 100 (x(1) - 1)^2: u = c constant, x(1) = c,
    J = c^2 + 100 (c - 1)^2 -> c = 100/101, J = 100/101. A constant control is in the
    piecewise-constant space and RK4 is exact for x' = const, so only solver tolerance
    (1e-8) separates the result from the formula."""
    model, x, u = integrator
    ocp = Ocp(model, horizon=1.0, intervals=10)
    ocp.minimize_integral(u**2)
    ocp.minimize_terminal(100 * (x - 1) ** 2)
    ocp.initial_state([0.0])
    res = ocp.solve(method="ipopt")
    assert res.stats["success"]
    assert res.objective == pytest.approx(100 / 101, rel=1e-6)
    assert np.allclose(res.u["u"], 100 / 101, rtol=1e-6)
    assert res.x["x"][-1] == pytest.approx(100 / 101, rel=1e-6)


@pytest.fixture(scope="module")
def spline_problem(integrator):
    ocp = lqr(integrator, 40)
    ocp.set_drive("u", SplineDrive(knots=np.linspace(0, T, 5), grid=ocp.grid, order=0))
    return ocp


def test_spline_drive_ipopt_and_nelder_mead_agree(spline_problem):
    ocp = spline_problem
    assert ocp.n_decisions == 5
    by_ipopt = ocp.solve(method="ipopt")
    by_nm = ocp.solve(method="nelder-mead", max_evaluations=3000)
    assert by_ipopt.stats["success"]
    assert by_nm.stats["method"] == "nelder-mead"
    assert by_nm.stats["status"] == "converged"         # not stopped by the cap
    assert by_nm.stats["evaluations"] < 3000
    # same 5-parameter problem, same simulator: Nelder-Mead's xatol (1e-8) leaves a
    # cost difference of order |dtheta|^2, far below 1e-4
    assert by_nm.objective == pytest.approx(by_ipopt.objective, rel=1e-4)
    assert np.allclose(by_nm.theta, by_ipopt.theta, atol=1e-4)
    # the control really is the natural cubic spline through the five nodal values:
    # at the knots (samples 0, 20, 40, ... of the 2-steps-per-interval grid) it equals them
    knots_idx = np.arange(0, 81, 20)
    assert np.allclose(by_ipopt.u["u"][knots_idx[:-1]], by_ipopt.theta[:-1], atol=1e-12)
    # and between the knots (interval midpoints too) it is that spline, evaluated
    # independently by CubicSpline: the per-interval Taylor law is exact for a cubic,
    # so only round-off separates them
    spline = CubicSpline(np.linspace(0, T, 5))
    t = by_ipopt.t[:-1]       # the last sample repeats the last step's control
    assert np.allclose(by_ipopt.u["u"][:-1], spline.evaluate(by_ipopt.theta, t), atol=1e-10)
    for res in (by_ipopt, by_nm):
        # five nodal values can only come close to the continuous optimum from above
        # (RK4 with a cubic control is accurate to ~1e-9 at this step)
        assert res.objective > J_STAR
        assert res.objective == pytest.approx(J_STAR, rel=0.02)


def test_gauss_newton_reaches_the_exact_hessian_optimum():
    """Gauss-Newton changes the path, not the optimum: on a nonlinear plant
    (x' = -x^3 + u) with a least-squares objective both Hessians give the same KKT point;
    on the LQR it also meets tanh(T)."""
    x, u = ca.SX.sym("x"), ca.SX.sym("u")
    results = {}
    for name, rhs in (("cubic", -x**3 + u), ("lqr", u)):
        for hessian in ("exact", "gauss-newton"):
            ocp = Ocp(Model.from_casadi(x, u, rhs), horizon=T, intervals=100)
            ocp.minimize_least_squares(ca.vertcat(x, u))
            ocp.initial_state([1.5])
            ocp.bound(u, -0.8, None)
            res = ocp.solve(method="ipopt", hessian=hessian)
            assert res.stats["success"], (name, hessian, res.stats["status"])
            assert res.stats["hessian"] == hessian
            results[name, hessian] = res
    for name in ("cubic", "lqr"):
        a, b = results[name, "exact"], results[name, "gauss-newton"]
        assert b.objective == pytest.approx(a.objective, rel=1e-7)
        # the controls agree to the solver's tolerance; largest (1e-4) where the bound lets go
        assert np.abs(b.u["u"] - a.u["u"]).max() < 1e-3
        assert np.abs(b.x["x"] - a.x["x"]).max() < 1e-5
    assert results["lqr", "exact"].u["u"].min() == pytest.approx(-0.8, abs=1e-6)  # the bound binds


def test_gauss_newton_needs_least_squares_terms(integrator):
    with pytest.raises(ValueError, match="gauss-newton.*minimize_least_squares"):
        lqr(integrator, 10).solve(method="ipopt", hessian="gauss-newton")
    with pytest.raises(ValueError, match="hessian 'newton': expected one of exact, gauss-newton"):
        lqr(integrator, 10).solve(method="ipopt", hessian="newton")
