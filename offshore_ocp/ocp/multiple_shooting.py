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
                            threads=None, jit=False, state_guess=None, hessian="exact"):
    """Transcribe and solve; returns a :class:`Result` with build and solve times apart.

    ``initial_guess``: drive parameters (default the drives' own guess); ``state_guess``:
    the states at the N + 1 nodes (nx x (N+1), e.g. from a closed-loop run), default the
    simulation of the initial drive.
    ``threads``: intervals are evaluated on that many threads (default: all cores, at most 4);
    ``jit``: compile the interval Function and its derivatives (faster solve, slower build).
    ``hessian``: "exact" (the Lagrangian's, IPOPT's default) or "gauss-newton" (the
    least-squares terms' 2 J^T J, every integral must be a least-squares one; the
    constraints' curvature is left out, which is cheap and works where the constraints
    are close to linear near the optimum).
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
    XF, Q, G, E, _, _, UE, R = Fmap(X[:, :-1], t0, W, ca.repmat(p, 1, N))
    _, path_f, _, terminal, path = ocp.functions()

    J = ca.sum2(Q) + terminal(ocp.horizon, X[:, -1], UE[:, -1], p)
    for j, (_, _, weight) in enumerate(ocp.peaks):
        J = J + weight * s[j]

    g, lbg, ubg = [], [], []

    def add(expr, lo, hi):
        g.append(ca.vec(expr))
        n = g[-1].numel()
        lbg.append(np.broadcast_to(lo, (n,)) if np.ndim(lo) == 0 else np.asarray(lo))
        ubg.append(np.broadcast_to(hi, (n,)) if np.ndim(hi) == 0 else np.asarray(hi))

    add(X[:, 1:] - XF, 0.0, 0.0)                                        # continuity
    x0_expr, x0_residual = ocp.initial_state_expr(theta, X[:, 0])
    free = [i for i in range(nx) if ca.is_equal(x0_expr[i], X[i, 0])]
    driven = [i for i in range(nx) if i not in free
              and (ca.depends_on(x0_expr[i], theta) or ca.depends_on(x0_expr[i], X))]
    fixed0 = np.asarray(ca.Function("x0c", [theta, X], [x0_expr])(0, 0)).ravel()
    if driven:
        add(X[driven, 0] - x0_expr[driven], 0.0, 0.0)   # drive-given and completed start values
    if x0_residual.numel():
        add(x0_residual, 0.0, 0.0)
    if path:
        lo = np.array([b.lower for b in path])
        hi = np.array([b.upper for b in path])
        steps = G.shape[1]
        add(G, np.tile(lo, steps), np.tile(hi, steps))
        # and at the end (the intervals' G holds every RK4 step's start, not the final time)
        add(path_f(ocp.horizon, X[:, -1], UE[:, -1], p), lo, hi)
    if ocp.peaks:
        n_e = E.shape[1]
        add(ca.repmat(s, 1, n_e) - E, 0.0, np.inf)
        add(ca.repmat(s, 1, n_e) + E, 0.0, np.inf)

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
    nlp = {"x": z, "p": p, "f": J, "g": ca.vertcat(*g)}
    opts = dict(SOLVER_OPTIONS[solver])
    opts.update(options or {})
    if hessian == "gauss-newton":
        opts["hess_lag"] = gauss_newton_hessian(z, p, R, J - ca.sum2(Q), ocp.interval_length / ocp.steps,
                                                sum(gi.numel() for gi in g))
    nlpsol = ca.nlpsol("ms", solver, nlp, opts)
    build_time = time.perf_counter() - t_build

    t_solve = time.perf_counter()
    sol = nlpsol(x0=z0, lbx=lbz, ubx=ubz, lbg=np.concatenate(lbg), ubg=np.concatenate(ubg),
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
        "nlp_variables": int(z.numel()), "nlp_constraints": int(sum(gi.numel() for gi in g)),
        "options": {k: v for k, v in opts.items() if not isinstance(v, dict)},
        "threads": threads, "jit": bool(jit), "hessian": hessian,
        "time_in_derivatives_s": float(sum(v for k, v in st.items()
                                           if k in ("t_wall_nlp_hess_l", "t_wall_nlp_jac_g", "t_wall_nlp_grad_f"))),
    }
    result = Result(float(sol["f"]), t, x, u, y, theta_opt, stats)
    stats["max_violation"] = max_violation(ocp, result)
    return result


def gauss_newton_hessian(z, p, R, rest, dt, n_g):
    """hess_lag for nlpsol: sigma (2 dt sum_j J_j^T J_j + Hessian of the non-integral
    objective terms); R holds the residuals at every RK4 step start (the integral
    int |r|^2 dt read as the rectangle rule; the MPC's sum of squares is dt = 1)."""
    Jr = ca.jacobian(ca.vec(R), z)
    H = 2.0 * dt * ca.mtimes(Jr.T, Jr)
    if ca.depends_on(rest, z):
        H = H + ca.hessian(rest, z)[0]
    sigma = ca.MX.sym("lam_f")
    lam_g = ca.MX.sym("lam_g", n_g)
    return ca.Function("nlp_hess_l", [z, p, sigma, lam_g], [ca.triu(sigma * H)],
                       ["x", "p", "lam_f", "lam_g"], ["hess_gamma_x_x"])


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
