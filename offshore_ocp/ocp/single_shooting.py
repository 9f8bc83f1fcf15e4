"""Single shooting: the whole horizon simulated from the drive parameters.

The interval Function is ``mapaccum``-ed over the horizon into one compiled CasADi
Function ``simulate(theta, p)``, so each evaluation is a fixed-step RK4 run in CasADi's
virtual machine, not a Python right-hand side. That function serves both the document's
method (Nelder-Mead on spline nodal values or harmonic parameters, section 10.2.2) and
every re-simulation (idle drum, finer-step checks).
"""
import time

import casadi as ca
import numpy as np

from .result import Result, trajectories


def build_simulator(ocp, steps=None):
    """Function (theta, p, x0) -> (J_integral+terminal, g, e, x_end, xs, us, x0_residual, u_end);
    p is :meth:`~offshore_ocp.ocp.Ocp.parameter_matrix` column by column (:func:`parameter_vector`).

    g holds every bound of the problem (state and control bounds too) at every step; the
    input x0 supplies the start values of the free initial states (others are ignored)."""
    F = ocp.interval_function(steps, as_path=True)
    N = ocp.intervals
    theta = ca.MX.sym("theta", ocp.n_decisions)
    p = ca.MX.sym("p", len(ocp.p) * N)            # the parameter matrix, column by column
    P = ca.reshape(p, len(ocp.p), N)
    x_free = ca.MX.sym("x0", ocp.model.nx)
    x0, residual = ocp.initial_state_expr(theta, x_free)
    W = ocp.interval_params(theta)
    t0 = ca.DM(ocp.grid[:-1]).T
    acc = F.mapaccum("horizon", N)
    XF, Q, G, E, XS, US, UE, _ = acc(x0, t0, W, P)
    _, _, _, terminal, _ = ocp.functions()
    x_end = XF[:, -1]
    J = ca.sum2(Q) + terminal(ocp.horizon, x_end, UE[:, -1], P[:, -1])
    return ca.Function("simulate", [theta, p, x_free], [J, G, E, x_end, XS, US, residual, UE[:, -1]],
                       ["theta", "p", "x0"], ["J", "g", "e", "x_end", "xs", "us", "x0_residual", "u_end"])


def parameter_vector(ocp):
    """The parameter matrix column by column: the simulator's and the NLP's p."""
    return ocp.parameter_matrix().ravel(order="F")


def peak_values(ocp, E):
    """max_t |e_i| for each peak term, from the per-step values E (n_peaks x N*steps)."""
    E = np.asarray(E)
    return np.abs(E).max(axis=1) if E.size else np.zeros(0)


def objective_value(ocp, J, E):
    peaks = peak_values(ocp, E)
    return float(J) + float(sum(w * v for (_, _, w), v in zip(ocp.peaks, peaks)))


def constraint_violation(ocp, G):
    """Largest violation of any bound along the trajectory, scaled by the bound."""
    _, _, path = ocp.variable_bounds(as_path=True)
    worst = 0.0
    G = np.asarray(G)
    for i, b in enumerate(path):
        row = G[i]
        v = np.maximum(np.maximum(b.lower - row, row - b.upper), 0.0).max() / b.scale
        worst = max(worst, float(v))
    return worst


def simulate(ocp, theta, steps=None, stats=None, initial=None):
    """Simulate a drive and return a :class:`Result` on the integration grid.

    ``initial`` gives the start values of free initial states (default ``ocp.x0``)."""
    sim = build_simulator(ocp, steps)
    x0 = ocp.x0 if initial is None else np.asarray(initial, dtype=float)
    J, G, E, x_end, XS, US, residual, u_end = sim(theta, parameter_vector(ocp), x0)
    t, x, u, y = trajectories(ocp, np.asarray(XS), np.asarray(US), np.asarray(x_end), np.asarray(u_end))
    residual = np.asarray(residual).reshape(-1)
    info = {"max_violation": constraint_violation(ocp, G),
            "max_initial_residual": float(np.abs(residual).max()) if residual.size else 0.0}
    info.update(stats or {})
    return Result(objective_value(ocp, J, E), t, x, u, y, np.asarray(theta, dtype=float), info)


def solve_nelder_mead(ocp, max_evaluations=4000, xatol=None, fatol=None, penalty=1e3,
                      initial_guess=None, progress=None):
    """The document's method: Nelder-Mead over the drive parameters with penalties.

    Path bounds (rope speed, acceleration, tension) and the drive's initial-state
    equalities enter as quadratic penalties scaled by the idle objective; parameter
    bounds (harmonic frequencies) go to scipy as bounds. The evaluation cap is reported,
    not hidden: ``stats['status']`` says when it was hit.
    """
    from scipy.optimize import minimize

    t_build = time.perf_counter()
    sim = build_simulator(ocp)
    _, _, path = ocp.variable_bounds(as_path=True)
    p = parameter_vector(ocp)
    theta0 = ocp_guess(ocp) if initial_guess is None else np.asarray(initial_guess, dtype=float)
    x0 = ocp.x0
    J_idle = max(objective_value(ocp, *[sim(np.zeros(ocp.n_decisions), p, x0)[i] for i in (0, 2)]), 1e-12)
    build_time = time.perf_counter() - t_build

    def penalised(theta):
        J, G, E, _, _, _, residual, _ = sim(theta, p, x0)
        value = objective_value(ocp, J, E)
        G = np.asarray(G)
        viol = 0.0
        for i, b in enumerate(path):
            row = G[i]
            viol += float(np.sum(np.maximum(np.maximum(b.lower - row, row - b.upper), 0.0) ** 2)) / b.scale**2
        residual = np.asarray(residual).reshape(-1)
        viol += float(np.sum(residual**2))
        return value + penalty * J_idle * viol

    lo, hi = np.concatenate([par.bounds()[0] for _, par, _ in ocp.decision_layout()]), \
        np.concatenate([par.bounds()[1] for _, par, _ in ocp.decision_layout()])
    scales = np.concatenate([par.scales() for _, par, _ in ocp.decision_layout()])
    simplex = np.vstack([theta0] + [theta0 + np.eye(theta0.size)[i] * scales[i]
                                    for i in range(theta0.size)])
    simplex = np.clip(simplex, np.where(np.isfinite(lo), lo, -np.inf), np.where(np.isfinite(hi), hi, np.inf))
    f0 = penalised(theta0)
    evaluations = [0]

    def counted(theta):
        evaluations[0] += 1
        if progress is not None:
            progress.update(1)
        return penalised(theta)

    options = {"maxfev": int(max_evaluations), "maxiter": int(max_evaluations),
               "xatol": xatol if xatol is not None else 1e-8 * float(np.max(scales)),
               "fatol": fatol if fatol is not None else 1e-12 * f0,
               "initial_simplex": simplex, "adaptive": theta0.size > 6}
    bounds = list(zip(np.where(np.isfinite(lo), lo, None), np.where(np.isfinite(hi), hi, None)))
    t_solve = time.perf_counter()
    res = minimize(counted, theta0, method="Nelder-Mead", options=options,
                   bounds=bounds if any(b != (None, None) for b in bounds) else None)
    solve_time = time.perf_counter() - t_solve
    hit_cap = res.nfev >= max_evaluations
    stats = {
        "method": "nelder-mead", "solver": "scipy.optimize.minimize(Nelder-Mead)",
        "success": bool(res.success) or hit_cap, "converged": bool(res.success),
        "status": "evaluation_cap_reached" if hit_cap else ("converged" if res.success else str(res.message)),
        "iterations": int(res.nit), "evaluations": int(res.nfev), "evaluation_cap": int(max_evaluations),
        "build_time_s": build_time, "solve_time_s": solve_time,
        "penalised_objective": float(res.fun), "penalty": penalty,
        "options": {k: v for k, v in options.items() if k != "initial_simplex"},
    }
    return simulate(ocp, res.x, stats=stats)


def ocp_guess(ocp):
    return np.concatenate([par.initial_guess() for _, par, _ in ocp.decision_layout()])
