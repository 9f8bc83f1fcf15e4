"""The multiple-shooting transcription's own derivatives: the constraint Jacobian by the
chain rule through the mapped intervals, and the path constraints' curvature in the
generalized Gauss-Newton Hessian, each against CasADi's AD of the same expressions; then
a solve where a bilinear (power-type) path limit binds, on both Hessians."""
import casadi as ca
import numpy as np
import pytest

from offshore_ocp import Model, Ocp
from offshore_ocp.ocp.multiple_shooting import constraint_jacobian, path_constraint_curvature

rng = np.random.default_rng(7)


def test_constraint_jacobian_is_casadis_jacobian():
    """A three-state nonlinear interval map over 12 intervals with continuity, per-step
    outputs and an end term: the chain-rule Jacobian equals ca.jacobian of g."""
    nx, N = 3, 12
    x, w, q = ca.SX.sym("x", nx), ca.SX.sym("w"), ca.SX.sym("q")
    xf = ca.vertcat(x[1] * ca.cos(w), ca.sin(x[0]) * x[2] + q * w, x[2] + 0.1 * w**3)
    G = ca.horzcat(x[0] * w, x[1] ** 2 - x[2])
    F = ca.Function("interval", [x, w, q], [xf, G])
    X, theta, p = ca.MX.sym("X", nx, N + 1), ca.MX.sym("theta", N), ca.MX.sym("p")
    z = ca.vertcat(ca.vec(X), theta)
    XF, GG = F.map(N)(X[:, :-1], theta.T, ca.repmat(p, 1, N))

    def build(XF, GG):
        return ca.vertcat(ca.vec(X[:, 1:] - XF), ca.vec(GG), X[0, -1] * GG[0, -1] + p * theta[0])

    g = build(XF, GG)
    ours = ca.Function("ours", [z, p], [constraint_jacobian(z, p, g, build, [XF, GG])])
    casadi = ca.Function("casadi", [z, p], [ca.jacobian(g, z)])
    for _ in range(3):
        z0, p0 = rng.normal(size=z.numel()), rng.normal()
        assert np.allclose(ca.densify(ours(z0, p0)).full(), ca.densify(casadi(z0, p0)).full(),
                           rtol=1e-12, atol=1e-12)


def test_path_constraint_curvature_is_the_exact_hessian_when_the_states_are_the_variables():
    """With x and u themselves the decision variables (dv/dz a selection) the curvature
    term is the exact Hessian of lam^T g; only omega and M enter (g = [M omega, M + x0])."""
    t, xs, us, ps = ca.SX.sym("t"), ca.SX.sym("x", 2), ca.SX.sym("u"), ca.SX.sym("p")
    path_f = ca.Function("path", [t, xs, us, ps], [ca.vertcat(us * xs[1] * (1 + t), us + xs[0] * ps)])
    m = 5
    Xv, Uv, p = ca.MX.sym("X", 2, m), ca.MX.sym("U", 1, m), ca.MX.sym("p")
    z = ca.vertcat(ca.vec(Xv), ca.vec(Uv))
    times = np.linspace(0.0, 1.0, m)
    g = ca.vec(path_f.map(m)(ca.DM(times).T, Xv, Uv, ca.repmat(p, 1, m)))
    term = path_constraint_curvature(path_f, z, p, {"path": 0}, [(times, Xv, Uv, ca.repmat(p, 1, m), "path")])
    lam = ca.MX.sym("lam", g.numel())
    ours = ca.Function("ours", [z, p, lam], [term(lam)])
    exact = ca.Function("exact", [z, p, lam], [ca.hessian(ca.dot(lam, g), z)[0]])
    z0, p0, l0 = rng.normal(size=z.numel()), 0.3, rng.normal(size=g.numel())
    assert np.allclose(ca.densify(ours(z0, p0, l0)).full(), ca.densify(exact(z0, p0, l0)).full(),
                       rtol=1e-12, atol=1e-12)
    # a linear path constraint has no curvature to add
    linear = ca.Function("path", [t, xs, us, ps], [us + xs[0]])
    assert path_constraint_curvature(linear, z, p, {"path": 0}, [(times, Xv, Uv, ca.repmat(p, 1, m), "path")]) is None


def reel_like_ocp():
    """A drum (omega' = (u + d(t) - c omega) / J) whose speed must follow a wave while the
    drive's power |u omega| is limited: the limit binds on the crests."""
    th, om = ca.SX.sym("theta"), ca.SX.sym("omega")
    u, t = ca.SX.sym("M"), ca.SX.sym("t")
    d = 2.0 * ca.sin(1.3 * t)
    model = Model.from_casadi(ca.vertcat(th, om), u, ca.vertcat(om, (u + d - 0.2 * om**3) / 1.5), t=t)
    ocp = Ocp(model, horizon=6.0, intervals=60, steps_per_interval=2)
    ocp.minimize_least_squares(om - 0.5 - 0.8 * ca.sin(1.3 * t))
    ocp.initial_state([0.0, 0.5])
    ocp.bound(u * om, -0.9, 0.9, name="drive_power")
    return ocp


@pytest.mark.parametrize("curvature", [False, True])
def test_bilinear_power_limit_same_optimum_on_both_hessians(curvature):
    a = reel_like_ocp().solve(method="ipopt", hessian="exact")
    b = reel_like_ocp().solve(method="ipopt", hessian="gauss-newton", path_curvature=curvature)
    assert a.stats["success"] and b.stats["success"]
    assert b.stats["path_curvature"] is curvature
    power = b.u["M"] * b.x["omega"]
    assert np.abs(power).max() == pytest.approx(0.9, abs=1e-6)      # the limit binds
    assert b.stats["max_violation"] < 1e-7
    assert b.objective == pytest.approx(a.objective, rel=1e-6)
    assert np.abs(b.u["M"] - a.u["M"]).max() < 1e-3
