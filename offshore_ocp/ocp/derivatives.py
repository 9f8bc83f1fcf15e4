"""Derivatives of the multiple-shooting NLP that CasADi's own AD would make dearer or
that it does not offer: the constraint Jacobian by the chain rule through the mapped
intervals, the generalized Gauss-Newton Hessian of least-squares objectives, and the path
constraints' own curvature to add to it.
"""
import casadi as ca


def constraint_jacobian(z, p, g, rebuild, inner):
    """dg/dz by the chain rule through the intervals' outputs ``inner`` (MX of the mapped
    interval call): dg/dz = (dg/dz)|_inner + (dg/dinner) (dinner/dz).

    Interval k's outputs depend on its own states and drive values only, so dinner/dz
    colours in about nx + 1 forward directions. CasADi's Jacobian of g itself sees X_k
    in the continuity rows of intervals k - 1 (identity) and k (the integrator) and
    needs about twice as many (measured on the reel: 0.58 s -> 0.3 s per Jacobian).
    ``rebuild(*placeholders)`` builds g again on placeholders for ``inner``.
    """
    held = [ca.MX.sym(f"inner{i}", v.numel()) for i, v in enumerate(inner)]
    g_held = rebuild(*(ca.reshape(h, v.shape) for h, v in zip(held, inner)))
    y_held = ca.vertcat(*held)
    parts = ca.Function("g_parts", [z, p, y_held], [ca.jacobian(g_held, z), ca.jacobian(g_held, y_held)])
    y = ca.vertcat(*(ca.vec(v) for v in inner))
    direct, through = parts(z, p, y)
    return direct + ca.mtimes(through, ca.jacobian(y, z))


def hessian_function(z, p, sigma, lam_g, H, upper=True):
    """nlpsol's hess_lag: (z, p, lam_f, lam_g) -> H, its upper triangle (IPOPT's) or the
    whole symmetric matrix (sqpmethod's)."""
    return ca.Function("nlp_hess_l", [z, p, sigma, lam_g], [ca.triu(H) if upper else H],
                       ["x", "p", "lam_f", "lam_g"], ["hess_gamma_x_x"])


def gauss_newton_lagrangian(H_residuals, rest, z, sigma, lam_g, curvature=None):
    """The generalized Gauss-Newton Hessian of the Lagrangian from its residuals' part
    ``H_residuals`` (2 dt sum_j J_j^T J_j): sigma (H_residuals + the Hessian of ``rest``, the
    objective's non-integral terms) [+ curvature(lam_g), the path constraints' own]."""
    if ca.depends_on(rest, z):
        H_residuals = H_residuals + ca.hessian(rest, z)[0]
    H = sigma * H_residuals
    return H if curvature is None else H + curvature(lam_g)


def gauss_newton_hessian(z, p, R, rest, dt, n_g, curvature=None, upper=True):
    """hess_lag for nlpsol, the generalized Gauss-Newton Hessian through CasADi's Jacobian
    of R, the residuals at every RK4 step start (the integral int |r|^2 dt read as the
    rectangle rule; the MPC's sum of squares is dt = 1); see :func:`gauss_newton_lagrangian`."""
    Jr = ca.jacobian(ca.vec(R), z)
    sigma, lam_g = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", n_g)
    H = gauss_newton_lagrangian(2.0 * dt * ca.mtimes(Jr.T, Jr), rest, z, sigma, lam_g, curvature)
    return hessian_function(z, p, sigma, lam_g, H, upper)


def path_constraint_curvature(path_f, z, p, offsets, where):
    """The path constraints' own curvature for a generalized Gauss-Newton Hessian
    (Messerer, Baumgaertner, Diehl 2021): sum_j J_j^T (sum_i lam_ij d2 g_i/dv2) J_j with
    v = (x, u) at the constraint's point j and J_j = dv_j/dz; the integrator's second
    derivatives (dv_j/dz's own curvature) are left out. Only the components of v that
    the constraints are nonlinear in enter (e.g. omega and M in |M omega| <= P).
    ``where``: (times, x values, u values, parameter columns, offset name in g) per group
    of points; ``p`` the NLP's parameter symbol.
    Returns lam_g -> MX, or None when every path constraint is linear in (x, u)."""
    if not path_f.numel_out() or "path" not in offsets:
        return None
    nx, nu = path_f.numel_in(1), path_f.numel_in(2)
    t, x, u, ps = ca.SX.sym("t"), ca.SX.sym("x", nx), ca.SX.sym("u", nu), ca.SX.sym("p", path_f.numel_in(3))
    mu = ca.SX.sym("mu", path_f.numel_out())
    v = ca.vertcat(x, u)
    H = ca.hessian(ca.dot(mu, path_f(t, x, u, ps)), v)[0]
    cols = sorted(set(H.sparsity().row()))
    if not cols:
        return None
    n = len(cols)
    curv = ca.Function("path_curvature", [t, x, u, ps, mu], [ca.densify(H[cols, cols])])
    n_path = path_f.numel_out()

    def term(lam_g):
        total = 0
        for times, xv, uv, pv, name in where:
            m = len(times)
            mu_v = ca.reshape(lam_g[offsets[name]:offsets[name] + n_path * m], n_path, m)
            blocks = curv.map(m)(ca.DM(times).T, xv, uv, pv, mu_v)
            sp = ca.diagcat(*[ca.Sparsity.dense(n, n)] * m)
            Jv = ca.jacobian(ca.vec(ca.vertcat(xv, uv)[cols, :]), z)
            total = total + ca.mtimes([Jv.T, ca.MX(sp, ca.vec(blocks)), Jv])
        return total
    return term
