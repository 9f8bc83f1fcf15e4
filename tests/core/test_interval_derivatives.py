"""The multiple-shooting NLP's derivatives assembled interval by interval
(``ocp/interval_derivatives.py``) against CasADi's AD of the same MX NLP: the objective's
gradient, the constraint Jacobian and the Lagrangian's Hessian at a perturbed start
point with random multipliers, on each device's OCP and drive kind; a drive that is not
linear in its parameters keeps CasADi's own."""
import casadi as ca
import numpy as np
import pytest
from conftest import problem_data

from offshore_ocp.devices import device_of
from offshore_ocp.io.config import parse_config
from offshore_ocp.ocp.multiple_shooting import MultipleShooting

rng = np.random.default_rng(11)


def built(name, **changes):
    cfg = parse_config(problem_data(name, **changes))
    return device_of(cfg).problem.build(cfg, "ipopt")


def dense(value):
    return np.asarray(ca.densify(value).full())


def relative_error(ours, theirs):
    return np.linalg.norm(ours - theirs) / max(np.linalg.norm(theirs), 1e-300)


def casadi_references(ms):
    sigma, lam = ca.MX.sym("sigma"), ca.MX.sym("lam", ms.g.numel())
    L = sigma * ms.J + ca.dot(lam, ms.g)
    return (ca.Function("casadi_grad_f", [ms.z, ms.p], [ms.J, ca.gradient(ms.J, ms.z)]),
            ca.Function("casadi_jac_g", [ms.z, ms.p], [ms.g, ca.jacobian(ms.g, ms.z)]),
            ca.Function("casadi_hess_l", [ms.z, ms.p, sigma, lam], [ca.triu(ca.hessian(L, ms.z)[0])]))


CASES = {
    "aframe piecewise constant": ("aframe_heave.yaml", {"horizon_s": 4.0}),
    "aframe spline, Omega2": ("aframe_heave.yaml", {"horizon_s": 4.0, "drive.kind": "spline",
                                                    "drive.spline.nodes": 11, "objective.kind": "omega2"}),
    "aframe in a sea state": ("aframe_heave.yaml", {"horizon_s": 4.0,
                                                    "vessel": {"sea_state": {"hs": 2.5, "tp": 9.0, "seed": 1}}}),
    "jib crane with limits": ("jib_crane_aux.yaml", {"horizon_s": 2.0}),
    "reel optimal drive": ("reel_lay.yaml", {"horizon_s": 1.0}),
}


@pytest.mark.parametrize("case", CASES)
def test_interval_derivatives_equal_casadis(case):
    name, changes = CASES[case]
    ocp = built(name, **changes)
    ms = MultipleShooting(ocp, "ipopt", threads=1)
    assert {"grad_f", "jac_g", "hess_lag"} <= set(ms.options)
    grad, jac, hess = casadi_references(ms)
    z0 = ms.initial_guess()
    z = z0 + 1e-3 * (np.abs(z0) + 1e-2) * rng.standard_normal(z0.size)
    p = ms.ocp.parameter_matrix().ravel(order="F")
    sigma, lam = 0.7, rng.standard_normal(ms.g.numel())
    f_ours, g_ours = ms.options["grad_f"](z, p)
    f_ref, g_ref = grad(z, p)
    assert abs(float(f_ours) - float(f_ref)) <= 1e-12 * max(abs(float(f_ref)), 1e-300)
    assert relative_error(dense(g_ours), dense(g_ref)) < 1e-10
    c_ours, J_ours = ms.options["jac_g"](z, p)
    c_ref, J_ref = jac(z, p)
    assert relative_error(dense(c_ours), dense(c_ref)) < 1e-12
    assert relative_error(dense(J_ours), dense(J_ref)) < 1e-10
    H_ours = dense(ms.options["hess_lag"](z, p, sigma, lam))
    assert relative_error(H_ours, dense(hess(z, p, sigma, lam))) < 1e-9


def test_a_drive_not_linear_in_its_parameters_keeps_casadis_derivatives():
    """The harmonic drive's frequencies are parameters: dv/dz is not constant."""
    ms = MultipleShooting(built("aframe_heave.yaml", horizon_s=4.0, **{"drive.kind": "harmonic"}), "ipopt",
                          threads=1)
    assert "hess_lag" not in ms.options and "grad_f" not in ms.options


@pytest.mark.parametrize("solver, path_curvature", (("ipopt", False), ("ipopt", True), ("sqp", True)))
def test_gauss_newton_interval_by_interval_equals_the_chain_rule(monkeypatch, solver, path_curvature):
    """The reel's least-squares optimal drive: the Gauss-Newton Hessian from the intervals'
    own residual Jacobians equals the one through CasADi's Jacobian of the mapped residuals,
    with and without the power limit's curvature, in the shape each solver takes (IPOPT the
    upper triangle, the SQP the whole matrix)."""
    ocp = built("reel_lay.yaml", horizon_s=1.0)
    ours = MultipleShooting(ocp, solver, threads=1, hessian="gauss-newton", path_curvature=path_curvature)
    monkeypatch.setattr(MultipleShooting, "interval_derivatives", False)
    theirs = MultipleShooting(ocp, solver, threads=1, hessian="gauss-newton", path_curvature=path_curvature)
    assert ours.derivatives is not None and theirs.derivatives is None
    z0 = ours.initial_guess()
    z = z0 + 1e-3 * (np.abs(z0) + 1e-2) * rng.standard_normal(z0.size)
    p = ocp.parameter_matrix().ravel(order="F")
    lam = rng.standard_normal(ours.g.numel())
    H_ours = dense(ours.options["hess_lag"](z, p, 0.7, lam))
    assert relative_error(H_ours, dense(theirs.options["hess_lag"](z, p, 0.7, lam))) < 1e-10
    assert np.allclose(H_ours, H_ours.T) == (solver == "sqp")
