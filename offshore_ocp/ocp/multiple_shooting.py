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

:class:`MultipleShooting` builds it step by step (variables, the mapped intervals,
objective, start values, constraints, bounds, derivatives, solver), then solves from an
initial guess and reads the result; :func:`solve_multiple_shooting` is the entry.

Derivatives (``derivatives.py``): the constraint Jacobian is assembled by the chain rule
through the mapped intervals' outputs (:func:`constraint_jacobian`, half the AD directions
of CasADi's own); ``hessian="gauss-newton"`` is the generalized Gauss-Newton one: the
least-squares terms' 2 J^T J, optionally plus the path constraints' own curvature
(:func:`path_constraint_curvature`).
"""
import os
import time
from collections import namedtuple

import casadi as ca
import numpy as np

from .controls import PiecewiseConstant
from .derivatives import constraint_jacobian, gauss_newton_hessian, path_constraint_curvature
from .interval_derivatives import interval_derivatives
from .result import Result, max_violation, trajectories
from .single_shooting import build_simulator, ocp_guess, parameter_vector, peak_values

__all__ = ["SOLVER_OPTIONS", "NLP_PLUGINS", "HESSIANS", "MultipleShooting", "solve_multiple_shooting",
           "constraint_jacobian", "gauss_newton_hessian", "path_constraint_curvature", "max_violation",
           "default_threads"]

SOLVER_OPTIONS = {
    "ipopt": {"ipopt.print_level": 0, "ipopt.sb": "yes", "print_time": False,
              "ipopt.tol": 1e-8, "ipopt.max_iter": 1000},
    "sqp": {"print_time": False, "print_header": False, "print_iteration": False,
            "print_status": False,
            "qpsol": "qrqp", "qpsol_options": {"print_iter": False, "print_header": False}},
}
# the project's solver names and CasADi's nlpsol plugins behind them (sqp: sqpmethod + qrqp)
NLP_PLUGINS = {"ipopt": "ipopt", "sqp": "sqpmethod", "fatrop": "fatrop"}


HESSIANS = ("exact", "gauss-newton")

# the interval Function's outputs, each mapped over the N intervals (see interval.py)
Intervals = namedtuple("Intervals", "xf q g e xs us u_end r")

# the solver's timers of the derivative evaluations
DERIVATIVE_TIMERS = ("t_wall_nlp_hess_l", "t_wall_nlp_jac_g", "t_wall_nlp_grad_f")


def solve_multiple_shooting(ocp, solver="ipopt", options=None, initial_guess=None,
                            threads=None, jit=False, state_guess=None, hessian="exact",
                            path_curvature=False):
    """Transcribe and solve; returns a :class:`Result` with build and solve times apart.

    ``initial_guess``: drive parameters (default the drive functions' own guess); ``state_guess``:
    the states at the N + 1 nodes (nx x (N+1), e.g. from a closed-loop run), default the
    simulation of the initial drive.
    ``threads``: intervals are evaluated on that many threads (default: all cores, at most 4);
    ``jit``: compile the interval Function and its derivatives (faster solve, slower build).
    ``hessian``: "exact" (the Lagrangian's, IPOPT's default) or "gauss-newton" (the
    least-squares terms' 2 J^T J, every integral must be a least-squares one; the
    constraints' curvature is left out, which is cheap and works where the dynamics are
    close to linear per interval). ``path_curvature`` (Gauss-Newton only) adds the path
    constraints' own curvature in (x, u): more work per iteration, which pays only where
    it saves iterations (docs/methods.md).
    """
    transcription = MultipleShooting(ocp, solver, options, threads, jit, hessian, path_curvature)
    return transcription.solve(initial_guess, state_guess)


def check_settings(ocp, solver, hessian):
    if solver not in SOLVER_OPTIONS:
        raise ValueError(f"solver {solver!r}: expected one of {sorted(SOLVER_OPTIONS)}")
    if hessian not in HESSIANS:
        raise ValueError(f"hessian {hessian!r}: expected one of {', '.join(HESSIANS)}")
    if hessian == "gauss-newton" and len(ocp.residuals) != len(ocp.integrals):
        raise ValueError("hessian 'gauss-newton': every integral objective must be added by "
                         "minimize_least_squares")


class ConstraintBlocks:
    """The NLP's g stacked block by block with its bounds, and where its named blocks start."""

    def __init__(self):
        self.g, self.lbg, self.ubg, self.offsets = [], [], [], {}

    def add(self, expr, lo, hi, name=None):
        """A block of g; ``lo``/``hi`` scalars (for every row) or one value per row."""
        if name:
            self.offsets[name] = sum(gi.numel() for gi in self.g)
        self.g.append(ca.vec(expr))
        n = self.g[-1].numel()
        self.lbg.append(np.broadcast_to(lo, (n,)) if np.ndim(lo) == 0 else np.asarray(lo))
        self.ubg.append(np.broadcast_to(hi, (n,)) if np.ndim(hi) == 0 else np.asarray(hi))

    def stacked(self):
        return ca.vertcat(*self.g), np.concatenate(self.lbg), np.concatenate(self.ubg), self.offsets


class MultipleShooting:
    """The multiple-shooting NLP of an :class:`~offshore_ocp.ocp.Ocp` and its solver, built
    once (the arguments as for :func:`solve_multiple_shooting`); :meth:`solve` solves it
    from an initial guess.

    ``interval_derivatives``: the constraint Jacobian and the exact Hessian assembled
    interval by interval (``interval_derivatives.py``); False keeps the chain rule through
    the mapped intervals and CasADi's Hessian of the MX NLP: the same matrices at more
    cost per iteration (the benchmarks compare the two)."""

    interval_derivatives = True

    def __init__(self, ocp, solver="ipopt", options=None, threads=None, jit=False, hessian="exact",
                 path_curvature=False):
        check_settings(ocp, solver, hessian)
        start = time.perf_counter()
        self.ocp, self.solver, self.hessian, self.jit = ocp, solver, hessian, bool(jit)
        self.path_curvature = bool(path_curvature and hessian == "gauss-newton")
        self.threads = default_threads() if threads is None else int(threads)
        self.add_variables()
        self.add_functions()
        self.add_start()
        self.derivatives = interval_derivatives(self, self.jit) if self.interval_derivatives else None
        self.add_intervals()
        self.add_objective()
        self.g, self.lbg, self.ubg, self.offsets = self.constraints(*self.held_outputs())
        self.add_bounds()
        self.options = self.solver_options(options)
        self.nlpsol = ca.nlpsol("ms", NLP_PLUGINS[solver], {"x": self.z, "p": self.p, "f": self.J, "g": self.g},
                                self.options)
        self.build_time_s = time.perf_counter() - start

    # ---- the NLP, step by step ----------------------------------------------------------
    def add_variables(self):
        """States at the nodes X, drive parameters theta, peak epigraph variables s; the
        model's parameters p."""
        ocp = self.ocp
        self.X = ca.MX.sym("X", ocp.model.nx, ocp.intervals + 1)
        self.theta = ca.MX.sym("theta", ocp.n_decisions)
        self.s = ca.MX.sym("s", len(ocp.peaks))
        self.p = ca.MX.sym("p", len(ocp.p) * ocp.intervals)        # the parameter matrix, column by column
        self.P = ca.reshape(self.p, len(ocp.p), ocp.intervals)
        self.z = ca.vertcat(ca.vec(self.X), self.theta, self.s)

    def add_functions(self):
        """The interval Function (SX), the drive functions' values per interval W, the functions of
        the horizon's end."""
        ocp = self.ocp
        self.F = ocp.interval_function()
        self.W = ocp.interval_params(self.theta)
        self.t0 = ca.DM(ocp.grid[:-1]).T
        _, self.path_f, _, self.terminal, self.path = ocp.functions()
        self.u_last = end_control(ocp)(ocp.grid[-2], self.W[:, -1])

    def add_intervals(self):
        """The interval Function mapped over the N intervals, on threads. With ``jit`` and
        the intervals' own derivatives, those are compiled (through the disk cache) and F
        stays SX (CasADi still differentiates f and g once, for the multipliers at the
        end); without them, CasADi compiles F and its derivatives."""
        ocp, N = self.ocp, self.ocp.intervals
        F = self.F
        if self.jit and self.derivatives is None:
            F = ocp.interval_function(jit=True)
        self.Fmap = F.map(N, "thread", self.threads) if self.threads > 1 else F.map(N)
        self.out = Intervals(*self.Fmap(self.X[:, :-1], self.t0, self.W, self.P))

    def add_objective(self):
        self.J = self.objective(self.out.q)

    def objective(self, q):
        """f from the intervals' integrals ``q`` (the real ones, or placeholders)."""
        ocp, X = self.ocp, self.X
        J = ca.sum2(q) + self.terminal(ocp.horizon, X[:, -1], self.u_last, self.P[:, -1])
        for j, (_, _, weight) in enumerate(ocp.peaks):
            J = J + weight * self.s[j]
        return J

    def add_start(self):
        """How x_0 is given: ``free`` entries are decision variables, ``driven`` ones follow
        the drive functions (equality constraints), the others are fixed to ``fixed0``."""
        X, nx = self.X, self.ocp.model.nx
        self.x0_expr, self.x0_residual = self.ocp.initial_state_expr(self.theta, X[:, 0])
        self.free = [i for i in range(nx) if ca.is_equal(self.x0_expr[i], X[i, 0])]
        self.driven = [i for i in range(nx) if i not in self.free
                       and (ca.depends_on(self.x0_expr[i], self.theta) or ca.depends_on(self.x0_expr[i], X))]
        self.fixed0 = np.asarray(ca.Function("x0c", [self.theta, X], [self.x0_expr])(0, 0)).ravel()

    def held_outputs(self):
        """The interval outputs g is built from (the Jacobian's chain rule goes through them)."""
        return [self.out.xf, self.out.g, self.out.e]

    def constraints(self, xf, g, e):
        """g, its bounds and where its named blocks start, from the intervals' outputs
        (the real ones, or placeholders)."""
        X, blocks = self.X, ConstraintBlocks()
        blocks.add(X[:, 1:] - xf, 0.0, 0.0)                                        # continuity
        if self.driven:
            blocks.add(X[self.driven, 0] - self.x0_expr[self.driven], 0.0, 0.0)   # drive-given start values
        if self.x0_residual.numel():
            blocks.add(self.x0_residual, 0.0, 0.0)
        if self.path:
            lo = np.array([b.lower for b in self.path])
            hi = np.array([b.upper for b in self.path])
            steps = g.shape[1]
            blocks.add(g, np.tile(lo, steps), np.tile(hi, steps), "path")
            # and at the end (the intervals' g holds every RK4 step's start, not the final time)
            blocks.add(self.path_f(self.ocp.horizon, X[:, -1], self.u_last, self.P[:, -1]), lo, hi, "path_end")
        if self.ocp.peaks:
            n_e = e.shape[1]
            blocks.add(ca.repmat(self.s, 1, n_e) - e, 0.0, np.inf)
            blocks.add(ca.repmat(self.s, 1, n_e) + e, 0.0, np.inf)
        return blocks.stacked()

    def add_bounds(self):
        """lbz, ubz: the state bounds at every node (fixed start values pinned), the drive functions'
        bounds (tightened by the control bounds) and s >= 0."""
        ocp, N = self.ocp, self.ocp.intervals
        (xlo, xhi), (ulo, uhi), _ = ocp.variable_bounds()
        self.Xlo = np.repeat(xlo.reshape(-1, 1), N + 1, axis=1)
        self.Xhi = np.repeat(xhi.reshape(-1, 1), N + 1, axis=1)
        for i in range(ocp.model.nx):
            if i not in self.driven and i not in self.free:    # free and drive-given starts keep the state bounds
                self.Xlo[i, 0] = self.Xhi[i, 0] = self.fixed0[i]
        tlo, thi = [], []
        for name, par, _ in ocp.decision_layout():
            lo, hi = par.bounds()
            if isinstance(par, PiecewiseConstant):
                lo = np.maximum(lo, ulo.get(name, -np.inf))
                hi = np.minimum(hi, uhi.get(name, np.inf))
            tlo.append(lo)
            thi.append(hi)
        self.lbz = np.concatenate([self.Xlo.ravel(order="F"), *tlo, np.zeros(len(ocp.peaks))])
        self.ubz = np.concatenate([self.Xhi.ravel(order="F"), *thi, np.full(len(ocp.peaks), np.inf)])

    # ---- derivatives and the solver -----------------------------------------------------
    def solver_options(self, options):
        """The solver's options: the defaults, the caller's, then the NLP's derivatives."""
        opts = dict(SOLVER_OPTIONS[self.solver])
        opts.update(options or {})
        z, p = self.z, self.p
        intervals = self.derivatives
        if intervals is not None:
            g, jac_g = intervals.jac_g()(z, p)
        else:
            g = self.g
            jac_g = constraint_jacobian(z, p, g, lambda *held: self.constraints(*held)[0], self.held_outputs())
        if self.solver == "ipopt":
            opts.setdefault("jac_g", ca.Function("nlp_jac_g", [z, p], [g, jac_g], ["x", "p"], ["g", "jac_g_x"]))
            if intervals is not None:
                opts.setdefault("grad_f", intervals.grad_f())
        else:
            opts.setdefault("jac_fg", ca.Function("nlp_jac_fg", [z, p], [self.J, ca.gradient(self.J, z), g, jac_g],
                                                  ["x", "p"], ["f", "grad_f_x", "g", "jac_g_x"]))
        if self.hessian == "gauss-newton":
            opts["hess_lag"] = self.gauss_newton()
        elif intervals is not None:
            opts.setdefault("hess_lag", intervals.hess_lag(upper=self.solver == "ipopt"))
        return opts

    def gauss_newton(self):
        """hess_lag: the residuals' 2 dt J^T J, the non-integral terms' Hessian and, on
        request, the path constraints' curvature."""
        ocp = self.ocp
        dt = ocp.interval_length / ocp.steps
        curvature = None
        if self.path_curvature:
            step_times = (ocp.grid[:-1, None] + np.arange(ocp.steps) * dt).ravel()
            X, out = self.X, self.out
            n_p = len(ocp.p)
            per_step = ca.reshape(ca.repmat(self.P, ocp.steps, 1), n_p, ocp.intervals * ocp.steps)
            curvature = path_constraint_curvature(self.path_f, self.z, self.p, self.offsets, [
                (step_times, out.xs, out.us, per_step, "path"),
                ([ocp.horizon], X[:, -1], self.u_last, self.P[:, -1], "path_end")])
        rest = self.objective(ca.DM.zeros(1, ocp.intervals))      # the terms outside the integrals
        if self.derivatives is not None:
            return self.derivatives.gauss_newton(rest, dt, curvature, upper=self.solver == "ipopt")
        return gauss_newton_hessian(self.z, self.p, self.out.r, rest, dt, self.g.numel(), curvature,
                                    upper=self.solver == "ipopt")

    # ---- the start point, the solve and its result --------------------------------------
    def initial_guess(self, initial_guess=None, state_guess=None):
        """z0: the given drive parameters (default the drive functions' own guess) and states at the
        nodes (default the simulation of that drive), clipped to the bounds; the peak
        variables at the simulation's peaks."""
        ocp, nx, N = self.ocp, self.ocp.model.nx, self.ocp.intervals
        theta0 = ocp_guess(ocp) if initial_guess is None else np.asarray(initial_guess, dtype=float)
        _, _, E0, x_end0, XS0, _, _, _ = build_simulator(ocp)(theta0, parameter_vector(ocp), ocp.x0)
        X0 = np.hstack([np.asarray(XS0)[:, ::ocp.steps], np.asarray(x_end0).reshape(-1, 1)])
        s0 = peak_values(ocp, E0)
        if state_guess is not None:
            X0 = np.asarray(state_guess, dtype=float)
            if X0.shape != (nx, N + 1):
                raise ValueError(f"state_guess must be {nx} x {N + 1}, not {X0.shape[0]} x {X0.shape[1]}")
        return np.concatenate([np.clip(X0, self.Xlo, self.Xhi).ravel(order="F"), theta0, s0])

    def solve(self, initial_guess=None, state_guess=None):
        """Solve from :meth:`initial_guess`; a :class:`Result` whose build time includes
        the start point's."""
        start = time.perf_counter()
        z0 = self.initial_guess(initial_guess, state_guess)
        build_time = self.build_time_s + time.perf_counter() - start
        t_solve = time.perf_counter()
        sol = self.nlpsol(x0=z0, lbx=self.lbz, ubx=self.ubz, lbg=self.lbg, ubg=self.ubg, p=parameter_vector(self.ocp))
        solve_time = time.perf_counter() - t_solve
        stats = self.stats(self.nlpsol.stats(), build_time, solve_time)
        result = self.result(np.asarray(sol["x"]).reshape(-1), float(sol["f"]), stats)
        stats["max_violation"] = max_violation(self.ocp, result)
        return result

    def result(self, zopt, objective, stats):
        """The trajectories on the integration grid: the intervals evaluated at the optimum."""
        ocp, nx, N = self.ocp, self.ocp.model.nx, self.ocp.intervals
        Xopt = zopt[: nx * (N + 1)].reshape((nx, N + 1), order="F")
        theta_opt = zopt[nx * (N + 1): nx * (N + 1) + ocp.n_decisions]
        W = ca.Function("W", [self.theta], [self.W])(theta_opt)
        P = ocp.parameter_matrix()
        out = Intervals(*(np.asarray(v) for v in self.Fmap(Xopt[:, :-1], self.t0, W, P)))
        t, x, u, y = trajectories(ocp, out.xs, out.us, Xopt[:, -1], out.u_end[:, -1])
        return Result(objective, t, x, u, y, theta_opt, stats)

    def stats(self, st, build_time, solve_time):
        return {
            "method": self.solver, "solver": NLP_PLUGINS[self.solver],
            "transcription": "multiple_shooting", "success": bool(st.get("success", False)),
            "status": str(st.get("return_status", "unknown")), "iterations": int(st.get("iter_count", -1)),
            "build_time_s": build_time, "solve_time_s": solve_time,
            "nlp_variables": int(self.z.numel()), "nlp_constraints": int(self.g.numel()),
            "options": {k: v for k, v in self.options.items() if not isinstance(v, (dict, ca.Function))},
            "threads": self.threads, "jit": self.jit, "hessian": self.hessian,
            "path_curvature": self.path_curvature,
            "time_in_derivatives_s": float(sum(v for k, v in st.items() if k in DERIVATIVE_TIMERS)),
        }


def end_control(ocp):
    """SX Function (t0, w) -> the drive functions' controls at the end of an interval that starts at
    t0: the last interval's, for the terms at the horizon's end, outside the map."""
    law, size = ocp.control_law()
    t0, w = ca.SX.sym("t0"), ca.SX.sym("w", size)
    return ca.Function("end_control", [t0, w], [law(t0, ocp.interval_length, w)])


def default_threads():
    return max(1, min(4, os.cpu_count() or 1))
