"""Receding-horizon multiple shooting for any Model whose parameters split into fixed ones
and per-interval inputs (a predicted disturbance, say).

Decision variables stage by stage, w = [x_0, u_0, x_1, u_1, ..., x_N], and constraints in
the same order (x_0 = x_hat, then x_{k+1} = F(x_k, u_k, d_k) for each k), so that fatrop's
structure detection sees an optimal-control problem and IPOPT the same NLP:

    min  sum_k |r(x_k, u_k)|^2 + |r(x_N, 0)|^2
    s.t. x_0 = x_hat,  x_{k+1} = F(x_k, u_k, [p_fixed; d_k])  (RK4, ``steps`` per interval)
         x_lo <= x_k <= x_hi,  u_lo <= u_k <= u_hi.

F is one SX Function, ``map``-ped over the horizon. Each ``solve`` is warm-started from
the previous solution shifted by one interval (its last interval repeated). The build
time and the time of every solve are kept apart.
"""
import time

import casadi as ca
import numpy as np

from ..ocp.derivatives import gauss_newton_hessian
from ..ocp.multiple_shooting import NLP_PLUGINS
from .horizon import HorizonLayout, interval_function
from .qp_solvers import qp_solver_options
from .rti import RealTimeIteration

SOLVERS = ("ipopt", "fatrop", "sqp")
HESSIANS = ("exact", "gauss-newton")
__all__ = ["RecedingHorizon", "horizon_from_config", "interval_function", "solver_hessian", "SOLVERS", "HESSIANS"]


def solver_hessian(solver, requested):
    """The Hessian a solver runs with: the requested one, except fatrop, whose CasADi
    interface takes no Hessian function and so always uses the exact one, and the RTI,
    whose QPs are Gauss-Newton by construction."""
    return {"fatrop": "exact", "sqp-rti": "gauss-newton"}.get(solver, requested)


JIT = {"jit": True, "compiler": "shell", "jit_options": {"flags": ["-O1"]}, "jit_cleanup": True}


def _solver_options(solver, n_g, max_iter, tol, jit, qp_solver="qrqp", max_step_s=None):
    common = {"expand": True, "print_time": False, **(JIT if jit else {})}
    if solver == "sqp":
        if qp_solver == "hpipm":
            raise ValueError("qp_solver 'hpipm' with solver 'sqp': the NLP's first constraint "
                             "(x_0 = x_hat) does not fit hpipm's stage layout; use solver 'sqp-rti'")
        return {**common, "print_header": False, "print_iteration": False,
                "print_status": False, "max_iter": max_iter, "tol_pr": tol, "tol_du": tol,
                "qpsol": qp_solver, "qpsol_options": qp_solver_options(qp_solver, max_iter=1000),
                "error_on_fail": False}
    if solver == "ipopt":
        budget = {} if max_step_s is None else {"max_wall_time": float(max_step_s)}
        return {**common,
                "ipopt": {"print_level": 0, "sb": "yes", "max_iter": max_iter, "tol": tol,
                          "warm_start_init_point": "yes", "mu_init": 1e-3,
                          "warm_start_bound_push": 1e-6, "warm_start_mult_bound_push": 1e-6,
                          "mu_strategy": "adaptive", **budget}}
    return {**common, "structure_detection": "auto",
            "equality": [True] * n_g, "debug": False,
            "fatrop": {"print_level": 0, "max_iter": max_iter, "tol": tol, "mu_init": 1e-3}}


class RecedingHorizon:
    """The horizon problem, built once; ``solve(x_hat, d)`` returns the first control.

    Parameters
    ----------
    model : the controller's model.
    intervals, interval : N and h (s).
    residual : SX expression (model symbols) whose squares summed are the stage cost.
    stage_inputs : names of the model's parameters that change per interval.
    state_bounds, control_bounds : {name: (lo, hi)}.
    solver : "ipopt", "fatrop" or "sqp".
    jit : compile the NLP's functions with the system C compiler (seconds at build time,
        a faster solve).
    hessian : "exact" or "gauss-newton" (2 J_r^T J_r of the residuals: positive
        semidefinite, so an SQP's QPs stay convex where the exact Hessian is not).
    qp_solver : the sqp's QP solver (qrqp, osqp or daqp).
    max_step_ms : the per-step budget. ipopt stops itself at it (``max_wall_time``); the sqp
        is run one iteration per call with the clock read between them, and stops before
        an iteration that would end past it; either applies its last iterate. fatrop's
        interface cannot be stopped and is refused.
    """

    def __init__(self, model, intervals, interval, residual, stage_inputs, steps=1,
                 state_bounds=None, control_bounds=None, solver="ipopt", max_iter=100,
                 tol=1e-6, jit=False, hessian="exact", qp_solver="qrqp", max_step_ms=None):
        if solver not in SOLVERS:
            raise ValueError(f"solver {solver!r}: expected one of {', '.join(SOLVERS)}")
        if max_step_ms is not None and solver == "fatrop":
            raise ValueError("max_step_ms: CasADi's fatrop interface cannot be stopped at a deadline; "
                             "use sqp, sqp-rti or ipopt")
        t0 = time.perf_counter()
        L = self.layout = HorizonLayout(model, intervals, interval, stage_inputs, steps, state_bounds,
                                        control_bounds)
        self.model, self.N, self.h, self.solver_name = model, L.N, L.h, solver
        self.stage_index, self.fixed_index, self.fixed_values = L.stage_index, L.fixed_index, L.fixed_values
        self.model_params, self.initial_guess = L.model_params, L.initial_guess
        self.max_step_s = None if max_step_ms is None else max_step_ms / 1e3
        nx, nu, N = model.nx, model.nu, self.N
        self.F = L.F
        cost = model.function("residual", ca.vec(residual))

        X = [ca.MX.sym(f"x{k}", nx) for k in range(N + 1)]
        U = [ca.MX.sym(f"u{k}", nu) for k in range(N)]
        x_hat = ca.MX.sym("x_hat", nx)
        D = ca.MX.sym("d", L.nd, N)
        pf = ca.MX.sym("p_fixed", self.fixed_index.size)
        P = L.parameter_matrix(D, pf)
        XF = self.F.map(N)(ca.horzcat(*X[:-1]), ca.horzcat(*U), P)
        R = cost.map(N)(0, ca.horzcat(*X[:-1]), ca.horzcat(*U), P)
        r = ca.vertcat(ca.vec(R), cost(0, X[-1], ca.DM.zeros(nu), P[:, -1]))
        J = ca.sumsqr(r)
        g = [X[0] - x_hat]
        w = [X[0]]
        for k in range(N):
            g.append(X[k + 1] - XF[:, k])
            w += [U[k], X[k + 1]]
        self.nlp = {"x": ca.vertcat(*w), "p": ca.vertcat(x_hat, ca.vec(D), pf), "f": J,
                    "g": ca.vertcat(*g)}
        n_g = self.nlp["g"].numel()
        self.options = _solver_options(solver, n_g, max_iter, tol, jit, qp_solver, self.max_step_s)
        if hessian not in HESSIANS:
            raise ValueError(f"hessian {hessian!r}: expected one of {', '.join(HESSIANS)}")
        if hessian == "gauss-newton" and solver == "fatrop":
            raise ValueError("hessian 'gauss-newton': CasADi's fatrop interface takes no Hessian "
                             "function (hess_lag); use hessian 'exact' with fatrop")
        self.hessian = hessian
        if hessian == "gauss-newton":    # the residuals are already summed without a step
            self.options["hess_lag"] = gauss_newton_hessian(self.nlp["x"], self.nlp["p"], r, ca.MX(0),
                                                            1.0, n_g)
        self.solver = ca.nlpsol("mpc", NLP_PLUGINS[solver], self.nlp, self.options)
        self.max_iter = int(max_iter)
        if self.max_step_s is not None and solver == "sqp":
            self.stepper = ca.nlpsol("mpc_step", NLP_PLUGINS[solver], self.nlp, {**self.options, "max_iter": 1})
        self.x_bounds, self.u_bounds = L.x_bounds, L.u_bounds
        self.lbw, self.ubw = L.lbw, L.ubw
        self.lbg = self.ubg = np.zeros(n_g)
        self.stride = L.stride
        self._w = self._lam_w = self._lam_g = None
        self.build_time_s = time.perf_counter() - t0
        self.solve_times, self.iterations, self.statuses = [], [], []
        self.budget_cuts = 0

    def solve(self, x_hat, stage_values, fixed_values=None):
        """Solve for the measured state x_hat and the inputs per interval (n_inputs x N);
        returns (u_0, dict with time, iterations, status, success)."""
        x_hat = np.asarray(x_hat, dtype=float).reshape(-1)
        d = self.layout.check_stage_values(stage_values)
        pf = self.fixed_values if fixed_values is None else np.asarray(fixed_values, dtype=float)
        p = np.r_[x_hat, d.ravel(order="F"), pf]
        if self._w is None:
            args = {"x0": self.initial_guess(x_hat, d, pf)}
        else:
            args = {"x0": self.layout.shift(self._w), "lam_x0": self.layout.shift(self._lam_w),
                    "lam_g0": np.r_[self._lam_g[self.model.nx:], self._lam_g[-self.model.nx:]]}
        t0 = time.perf_counter()
        if self.max_step_s is not None and self.solver_name == "sqp":
            sol, st, cut = self._solve_in_budget(p, args, t0)
        else:
            sol = self.solver(p=p, lbx=self.lbw, ubx=self.ubw, lbg=self.lbg, ubg=self.ubg, **args)
            st = self.solver.stats()
            cut = self.max_step_s is not None and st.get("return_status") == "Maximum_WallTime_Exceeded"
        elapsed = time.perf_counter() - t0
        self.budget_cuts += int(cut)
        self._w = np.asarray(sol["x"]).ravel()
        self._lam_w = np.asarray(sol["lam_x"]).ravel()
        self._lam_g = np.asarray(sol["lam_g"]).ravel()
        self.solve_times.append(elapsed)
        self.iterations.append(int(st.get("iter_count", -1)))
        status = "budget_cut" if cut else str(st.get("return_status", "unknown"))
        self.statuses.append(status)
        nx, nu = self.model.nx, self.model.nu
        u0 = self._w[nx:nx + nu].copy()
        usable = cut and np.all(np.isfinite(u0))     # the last iterate, to the limiter
        return u0, {"time_s": elapsed, "iterations": self.iterations[-1], "status": status,
                    "success": bool(st.get("success", False)) or bool(usable), "budget_cut": cut}

    def _solve_in_budget(self, p, args, t0):
        """The sqp one iteration at a time while the next one is expected to end within
        the budget (its time taken as the last one's)."""
        iterations, last = 0, 0.0
        while True:
            t = time.perf_counter()
            sol = self.stepper(p=p, lbx=self.lbw, ubx=self.ubw, lbg=self.lbg, ubg=self.ubg, **args)
            st = dict(self.stepper.stats())
            last = time.perf_counter() - t
            iterations += max(int(st.get("iter_count", 0)), 0)
            if st.get("success") or iterations >= self.max_iter:
                break
            if time.perf_counter() - t0 + last > self.max_step_s:
                st["iter_count"] = iterations
                return sol, st, True
            args = {"x0": sol["x"], "lam_x0": sol["lam_x"], "lam_g0": sol["lam_g"]}
        st["iter_count"] = iterations
        return sol, st, False

    def predicted(self):
        """The last solution: states (nx x N+1) and controls (nu x N)."""
        return self.layout.trajectories(self._w)


def default_qp_solver(solver):
    """The QP solver a solver runs on unless the file names one: hpipm for the RTI (its QPs
    keep the stage structure), qrqp for the sqp."""
    return "hpipm" if solver == "sqp-rti" else "qrqp"


def horizon_from_config(m, model, intervals, period, residual, stage_inputs, state_bounds, control_bounds,
                        solver=None, qp_solver=None, compiled=None):
    """The horizon controller of ``closed_loop.mpc`` (``m``): a :class:`RecedingHorizon` or,
    for ``sqp-rti``, a :class:`~offshore_ocp.control.rti.RealTimeIteration`; ``solver`` and
    ``qp_solver`` override the file's; ``compiled``: the RTI's phases loaded from generated
    code (``control/compiled_mpc.py``), run instead of CasADi's virtual machine."""
    solver = "sqp-rti" if compiled is not None else (solver or m.solver)
    qp_solver = qp_solver or m.qp_solver or default_qp_solver(solver)
    if solver == "sqp-rti":
        rti = RealTimeIteration(model, intervals, period, residual, stage_inputs, steps=m.steps_per_interval,
                                state_bounds=state_bounds, control_bounds=control_bounds, qp_solver=qp_solver,
                                qp_max_iter=m.qp_max_iter, max_step_ms=m.max_step_ms, functions=compiled)
        rti.compiled = compiled is not None
        return rti
    return RecedingHorizon(model, intervals, period, residual, stage_inputs, steps=m.steps_per_interval,
                           state_bounds=state_bounds, control_bounds=control_bounds, solver=solver,
                           max_iter=m.max_iter, tol=m.tol, jit=m.jit, hessian=solver_hessian(solver, m.hessian),
                           qp_solver=qp_solver, max_step_ms=m.max_step_ms)
