"""Direct multiple shooting.

Decision vector z = [X (states at the N+1 nodes); theta (drive parameters); s (peak
epigraph variables)]. The interval Function (SX, RK4 steps + quadrature) is built once
and mapped over the N intervals inside an MX NLP, so the NLP graph has one call node
per output instead of N copies of the integrator:

    min   sum_k q_k + terminal(x_N) + sum_j w_j s_j
    s.t.  x_{k+1} = F(x_k, t_k, w_k(theta))         (continuity)
          x_0 = x0 (fixed entries) / drive-given chain values
          g_lo <= g(t, x, u) <= g_hi at every RK step (path bounds)
          -s_j <= e_j(t, x, u) <= s_j at every RK step (peak objective, 10.37.2)
          variable bounds on states and piecewise-constant controls.

Derivatives: the constraint Jacobian is assembled by the chain rule through the mapped
intervals' outputs (:func:`constraint_jacobian`, half the AD directions of CasADi's own);
``hessian="gauss-newton"`` is the generalized Gauss-Newton one: the least-squares terms'
2 J^T J, optionally plus the path constraints' own curvature (:func:`path_constraint_curvature`).
"""
import os
import time

import casadi as ca
import numpy as np

from .controls import PiecewiseConstant
from .result import Result, trajectories
from .single_shooting import build_simulator, ocp_guess, peak_values

SOLVER_OPTIONS = {
    "ipopt": {"ipopt.print_level": 0, "ipopt.sb": "yes", "print_time": False,
              "ipopt.tol": 1e-8, "ipopt.max_iter": 1000},
    "sqpmethod": {"print_time": False, "print_header": False, "print_iteration": False,
                  "print_status": False,
                  "qpsol": "qrqp", "qpsol_options": {"print_iter": False, "print_header": False}},
}


HESSIANS = ("exact", "gauss-newton")


def solve_multiple_shooting(ocp, solver="ipopt", options=None, initial_guess=None,
                            threads=None, jit=False, state_guess=None, hessian="exact",
                            path_curvature=False):
    """Transcribe and solve; returns a :class:`Result` with build and solve times apart.

    ``initial_guess``: drive parameters (default the drives' own guess); ``state_guess``:
    the states at the N + 1 nodes (nx x (N+1), e.g. from a closed-loop run), default the
    simulation of the initial drive.
    ``threads``: intervals are evaluated on that many threads (default: all cores, at most 4);
    ``jit``: compile the interval Function and its derivatives (faster solve, slower build).
    ``hessian``: "exact" (the Lagrangian's, IPOPT's default) or "gauss-newton" (the
    least-squares terms' 2 J^T J, every integral must be a least-squares one; the
    constraints' curvature is left out, which is cheap and works where the dynamics are
    close to linear per interval). ``path_curvature`` (Gauss-Newton only) adds the path
    constraints' own curvature in (x, u), at about 25 % more time per iteration (reel,
    power limit binding: 42 iterations instead of 72 from a poor start, 42 instead of 39
    from a good one).
    """
    if solver not in SOLVER_OPTIONS:
        raise ValueError(f"solver {solver!r}: expected one of {sorted(SOLVER_OPTIONS)}")
    if hessian not in HESSIANS:
        raise ValueError(f"hessian {hessian!r}: expected one of {', '.join(HESSIANS)}")
    if hessian == "gauss-newton" and len(ocp.residuals) != len(ocp.integrals):
        raise ValueError("hessian 'gauss-newton': every integral objective must be added by "
                         "minimize_least_squares")
    t_build = time.perf_counter()
    model, N = ocp.model, ocp.intervals
    nx = model.nx
    F = ocp.interval_function(jit=jit)
    threads = default_threads() if threads is None else int(threads)
    Fmap = F.map(N, "thread", threads) if threads > 1 else F.map(N)

    X = ca.MX.sym("X", nx, N + 1)
    theta = ca.MX.sym("theta", ocp.n_decisions)
    s = ca.MX.sym("s", len(ocp.peaks))
    p = ca.MX.sym("p", len(ocp.p))
    W = ocp.interval_params(theta)
    t0 = ca.DM(ocp.grid[:-1]).T
    XF, Q, G, E, XS, US, UE, R = Fmap(X[:, :-1], t0, W, ca.repmat(p, 1, N))
    _, path_f, _, terminal, path = ocp.functions()

    J = ca.sum2(Q) + terminal(ocp.horizon, X[:, -1], UE[:, -1], p)
    for j, (_, _, weight) in enumerate(ocp.peaks):
        J = J + weight * s[j]

    x0_expr, x0_residual = ocp.initial_state_expr(theta, X[:, 0])
    free = [i for i in range(nx) if ca.is_equal(x0_expr[i], X[i, 0])]
    driven = [i for i in range(nx) if i not in free
              and (ca.depends_on(x0_expr[i], theta) or ca.depends_on(x0_expr[i], X))]
    fixed0 = np.asarray(ca.Function("x0c", [theta, X], [x0_expr])(0, 0)).ravel()

    def constraints(XF, G, E, UE):
        """g, its bounds and where its named blocks start, from the intervals' outputs
        (the real ones, or placeholders)."""
        g, lbg, ubg, offsets = [], [], [], {}

        def add(expr, lo, hi, name=None):
            if name:
                offsets[name] = sum(gi.numel() for gi in g)
            g.append(ca.vec(expr))
            n = g[-1].numel()
            lbg.append(np.broadcast_to(lo, (n,)) if np.ndim(lo) == 0 else np.asarray(lo))
            ubg.append(np.broadcast_to(hi, (n,)) if np.ndim(hi) == 0 else np.asarray(hi))

        add(X[:, 1:] - XF, 0.0, 0.0)                                        # continuity
        if driven:
            add(X[driven, 0] - x0_expr[driven], 0.0, 0.0)   # drive-given and completed start values
        if x0_residual.numel():
            add(x0_residual, 0.0, 0.0)
        if path:
            lo = np.array([b.lower for b in path])
            hi = np.array([b.upper for b in path])
            steps = G.shape[1]
            add(G, np.tile(lo, steps), np.tile(hi, steps), "path")
            # and at the end (the intervals' G holds every RK4 step's start, not the final time)
            add(path_f(ocp.horizon, X[:, -1], UE[:, -1], p), lo, hi, "path_end")
        if ocp.peaks:
            n_e = E.shape[1]
            add(ca.repmat(s, 1, n_e) - E, 0.0, np.inf)
            add(ca.repmat(s, 1, n_e) + E, 0.0, np.inf)
        return ca.vertcat(*g), np.concatenate(lbg), np.concatenate(ubg), offsets

    g, lbg, ubg, offsets = constraints(XF, G, E, UE)

    # variable bounds and the initial guess (the idle-drum simulation)
    (xlo, xhi), (ulo, uhi), _ = ocp.variable_bounds()
    Xlo = np.repeat(xlo.reshape(-1, 1), N + 1, axis=1)
    Xhi = np.repeat(xhi.reshape(-1, 1), N + 1, axis=1)
    for i in range(nx):
        if i not in driven and i not in free:    # free and drive-given starts keep the state bounds
            Xlo[i, 0] = Xhi[i, 0] = fixed0[i]
    tlo, thi = [], []
    for name, par, sl in ocp.decision_layout():
        lo, hi = par.bounds()
        if isinstance(par, PiecewiseConstant):
            lo = np.maximum(lo, ulo.get(name, -np.inf))
            hi = np.minimum(hi, uhi.get(name, np.inf))
        tlo.append(lo)
        thi.append(hi)
    theta0 = ocp_guess(ocp) if initial_guess is None else np.asarray(initial_guess, dtype=float)
    sim = build_simulator(ocp)
    _, _, E0, x_end0, XS0, _, _, _ = sim(theta0, ocp.param_values, ocp.x0)
    steps = ocp.steps
    X0 = np.hstack([np.asarray(XS0)[:, ::steps], np.asarray(x_end0).reshape(-1, 1)])
    s0 = peak_values(ocp, E0)
    if state_guess is not None:
        X0 = np.asarray(state_guess, dtype=float)
        if X0.shape != (nx, N + 1):
            raise ValueError(f"state_guess must be {nx} x {N + 1}, not {X0.shape[0]} x {X0.shape[1]}")

    z = ca.vertcat(ca.vec(X), theta, s)
    lbz = np.concatenate([Xlo.ravel(order="F"), *tlo, np.zeros(len(ocp.peaks))])
    ubz = np.concatenate([Xhi.ravel(order="F"), *thi, np.full(len(ocp.peaks), np.inf)])
    z0 = np.concatenate([np.clip(X0, Xlo, Xhi).ravel(order="F"), theta0, s0])
    nlp = {"x": z, "p": p, "f": J, "g": g}
    opts = dict(SOLVER_OPTIONS[solver])
    opts.update(options or {})
    jac_g = constraint_jacobian(z, p, g, lambda *held: constraints(*held)[0], [XF, G, E, UE])
    if solver == "ipopt":
        opts.setdefault("jac_g", ca.Function("nlp_jac_g", [z, p], [g, jac_g], ["x", "p"], ["g", "jac_g_x"]))
    else:
        opts.setdefault("jac_fg", ca.Function("nlp_jac_fg", [z, p], [J, ca.gradient(J, z), g, jac_g],
                                              ["x", "p"], ["f", "grad_f_x", "g", "jac_g_x"]))
    if hessian == "gauss-newton":
        dt = ocp.interval_length / ocp.steps
        curvature = None
        if path_curvature:
            step_times = (ocp.grid[:-1, None] + np.arange(ocp.steps) * dt).ravel()
            curvature = path_constraint_curvature(path_f, z, p, offsets, [
                (step_times, XS, US, "path"), ([ocp.horizon], X[:, -1], UE[:, -1], "path_end")])
        opts["hess_lag"] = gauss_newton_hessian(z, p, R, J - ca.sum2(Q), dt, g.numel(), curvature)
    nlpsol = ca.nlpsol("ms", solver, nlp, opts)
    build_time = time.perf_counter() - t_build

    t_solve = time.perf_counter()
    sol = nlpsol(x0=z0, lbx=lbz, ubx=ubz, lbg=lbg, ubg=ubg,
                 p=ocp.param_values)
    solve_time = time.perf_counter() - t_solve
    st = nlpsol.stats()

    zopt = np.asarray(sol["x"]).reshape(-1)
    Xopt = zopt[: nx * (N + 1)].reshape((nx, N + 1), order="F")
    theta_opt = zopt[nx * (N + 1): nx * (N + 1) + ocp.n_decisions]
    _, _, _, _, XS, US_, UE_, _ = (np.asarray(v) for v in Fmap(Xopt[:, :-1], t0, ca.Function("W", [theta], [W])(theta_opt),
                                                            np.repeat(ocp.param_values.reshape(-1, 1), N, axis=1)))
    t, x, u, y = trajectories(ocp, XS, US_, Xopt[:, -1], UE_[:, -1])
    stats = {
        "method": solver, "solver": solver,
        "transcription": "multiple_shooting", "success": bool(st.get("success", False)),
        "status": str(st.get("return_status", "unknown")), "iterations": int(st.get("iter_count", -1)),
        "build_time_s": build_time, "solve_time_s": solve_time,
        "nlp_variables": int(z.numel()), "nlp_constraints": int(g.numel()),
        "options": {k: v for k, v in opts.items() if not isinstance(v, (dict, ca.Function))},
        "threads": threads, "jit": bool(jit), "hessian": hessian,
        "path_curvature": bool(path_curvature and hessian == "gauss-newton"),
        "time_in_derivatives_s": float(sum(v for k, v in st.items()
                                           if k in ("t_wall_nlp_hess_l", "t_wall_nlp_jac_g", "t_wall_nlp_grad_f"))),
    }
    result = Result(float(sol["f"]), t, x, u, y, theta_opt, stats)
    stats["max_violation"] = max_violation(ocp, result)
    return result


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


def gauss_newton_hessian(z, p, R, rest, dt, n_g, curvature=None):
    """hess_lag for nlpsol: sigma (2 dt sum_j J_j^T J_j + Hessian of the non-integral
    objective terms) [+ curvature(lam_g), the path constraints' own curvature]; R holds
    the residuals at every RK4 step start (the integral int |r|^2 dt read as the
    rectangle rule; the MPC's sum of squares is dt = 1)."""
    Jr = ca.jacobian(ca.vec(R), z)
    H = 2.0 * dt * ca.mtimes(Jr.T, Jr)
    if ca.depends_on(rest, z):
        H = H + ca.hessian(rest, z)[0]
    sigma = ca.MX.sym("lam_f")
    lam_g = ca.MX.sym("lam_g", n_g)
    H = sigma * H
    if curvature is not None:
        H = H + curvature(lam_g)
    return ca.Function("nlp_hess_l", [z, p, sigma, lam_g], [ca.triu(H)],
                       ["x", "p", "lam_f", "lam_g"], ["hess_gamma_x_x"])


def path_constraint_curvature(path_f, z, p, offsets, where):
    """The path constraints' own curvature for a generalized Gauss-Newton Hessian
    (Messerer, Baumgaertner, Diehl 2021): sum_j J_j^T (sum_i lam_ij d2 g_i/dv2) J_j with
    v = (x, u) at the constraint's point j and J_j = dv_j/dz; the integrator's second
    derivatives (dv_j/dz's own curvature) are left out. Only the components of v that
    the constraints are nonlinear in enter (e.g. omega and M in |M omega| <= P).
    ``where``: (times, x values, u values, offset name in g) per group of points.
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
        for times, xv, uv, name in where:
            m = len(times)
            mu_v = ca.reshape(lam_g[offsets[name]:offsets[name] + n_path * m], n_path, m)
            blocks = curv.map(m)(ca.DM(times).T, xv, uv, ca.repmat(p, 1, m), mu_v)
            sp = ca.diagcat(*[ca.Sparsity.dense(n, n)] * m)
            Jv = ca.jacobian(ca.vec(ca.vertcat(xv, uv)[cols, :]), z)
            total = total + ca.mtimes([Jv.T, ca.MX(sp, ca.vec(blocks)), Jv])
        return total
    return term


def max_violation(ocp, result):
    """Largest scaled violation of any bound on the solution's integration grid."""
    worst = 0.0
    for b in ocp.bounds:
        values = np.asarray(ocp.model.function("b", b.expr).map(result.t.size)(
            result.t.reshape(1, -1), np.vstack([result.x[n] for n in ocp.x.names]),
            np.vstack([result.u[n] for n in ocp.u.names]),
            np.repeat(ocp.param_values.reshape(-1, 1), result.t.size, axis=1))).ravel()
        v = np.maximum(np.maximum(b.lower - values, values - b.upper), 0.0).max() / b.scale
        worst = max(worst, float(v))
    return worst


def default_threads():
    return max(1, min(4, os.cpu_count() or 1))
