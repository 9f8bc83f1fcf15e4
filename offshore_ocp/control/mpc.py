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
from ..ocp.interval import rk4_interval
from ..ocp.multiple_shooting import NLP_PLUGINS

SOLVERS = ("ipopt", "fatrop", "sqp")
HESSIANS = ("exact", "gauss-newton")


def interval_function(model, h, steps):
    """SX Function (x, u, p) -> x after ``steps`` RK4 steps over <0, h> with u held."""
    x = ca.SX.sym("x", model.nx)
    u = ca.SX.sym("u", model.nu)
    p = ca.SX.sym("p", len(model.p))
    return rk4_interval("F", lambda t, s: model.rhs(t, s, u, p), h, steps, {"x": x, "u": u, "p": p}, x)


def solver_hessian(solver, requested):
    """The Hessian a solver runs with: the requested one, except fatrop, whose CasADi
    interface takes no Hessian function and so always uses the exact one."""
    return "exact" if solver == "fatrop" else requested


JIT = {"jit": True, "compiler": "shell", "jit_options": {"flags": ["-O1"]}, "jit_cleanup": True}


def _solver_options(solver, n_g, max_iter, tol, jit):
    common = {"expand": True, "print_time": False, **(JIT if jit else {})}
    if solver == "sqp":
        return {**common, "print_header": False, "print_iteration": False,
                "print_status": False, "max_iter": max_iter, "tol_pr": tol, "tol_du": tol,
                "qpsol": "qrqp", "qpsol_options": {"print_iter": False, "print_header": False,
                                                   "error_on_fail": False},
                "error_on_fail": False}
    if solver == "ipopt":
        return {**common,
                "ipopt": {"print_level": 0, "sb": "yes", "max_iter": max_iter, "tol": tol,
                          "warm_start_init_point": "yes", "mu_init": 1e-3,
                          "warm_start_bound_push": 1e-6, "warm_start_mult_bound_push": 1e-6,
                          "mu_strategy": "adaptive"}}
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
    solver : "ipopt" or "fatrop".
    jit : compile the NLP's functions with the system C compiler (seconds at build time,
        a faster solve).
    hessian : "exact" or "gauss-newton" (2 J_r^T J_r of the residuals: positive
        semidefinite, so an SQP's QPs stay convex where the exact Hessian is not).
    """

    def __init__(self, model, intervals, interval, residual, stage_inputs, steps=1,
                 state_bounds=None, control_bounds=None, solver="ipopt", max_iter=100,
                 tol=1e-6, jit=False, hessian="exact"):
        if solver not in SOLVERS:
            raise ValueError(f"solver {solver!r}: expected one of {', '.join(SOLVERS)}")
        if int(intervals) < 1 or int(steps) < 1 or not interval > 0:
            raise ValueError("intervals and steps must be >= 1, interval > 0")
        t0 = time.perf_counter()
        self.model, self.N, self.h, self.solver_name = model, int(intervals), float(interval), solver
        names = list(model.p.names)
        for n in stage_inputs:
            if n not in names:
                raise KeyError(f"stage input {n!r} is not a parameter of {model.name}")
        self.stage_index = np.array([names.index(n) for n in stage_inputs], dtype=int)
        self.fixed_index = np.array([i for i in range(len(names)) if i not in self.stage_index], dtype=int)
        self.fixed_values = np.asarray(model.param_values, dtype=float)[self.fixed_index]
        nx, nu, N = model.nx, model.nu, self.N
        F = self.F = interval_function(model, self.h, int(steps))
        cost = model.function("residual", ca.vec(residual))

        X = [ca.MX.sym(f"x{k}", nx) for k in range(N + 1)]
        U = [ca.MX.sym(f"u{k}", nu) for k in range(N)]
        x_hat = ca.MX.sym("x_hat", nx)
        D = ca.MX.sym("d", self.stage_index.size, N)
        pf = ca.MX.sym("p_fixed", self.fixed_index.size)
        P = ca.MX(len(names), N)
        P[self.fixed_index.tolist(), :] = ca.repmat(pf, 1, N)
        P[self.stage_index.tolist(), :] = D
        XF = F.map(N)(ca.horzcat(*X[:-1]), ca.horzcat(*U), P)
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
        self.options = _solver_options(solver, n_g, max_iter, tol, jit)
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

        xlo, xhi = np.full(nx, -np.inf), np.full(nx, np.inf)
        for n, (lo, hi) in (state_bounds or {}).items():
            i = model.x.index(n)
            xlo[i], xhi[i] = lo, hi
        ulo, uhi = np.full(nu, -np.inf), np.full(nu, np.inf)
        for n, (lo, hi) in (control_bounds or {}).items():
            i = model.u.index(n)
            ulo[i], uhi[i] = lo, hi
        self.x_bounds, self.u_bounds = (xlo, xhi), (ulo, uhi)
        stage_lo, stage_hi = np.r_[ulo, xlo], np.r_[uhi, xhi]
        self.lbw = np.r_[np.full(nx, -np.inf), np.tile(stage_lo, N)]   # x_0 is fixed by g
        self.ubw = np.r_[np.full(nx, np.inf), np.tile(stage_hi, N)]
        self.lbg = self.ubg = np.zeros(n_g)
        self.stride = nu + nx
        self._w = self._lam_w = self._lam_g = None
        self.build_time_s = time.perf_counter() - t0
        self.solve_times, self.iterations, self.statuses = [], [], []

    def initial_guess(self, x_hat, stage_values, fixed_values):
        """The first solve's start: zero controls and the states they give (a rollout of
        the model over the horizon with this solve's inputs)."""
        nu = self.model.nu
        w, x = [x_hat], x_hat
        for k in range(self.N):
            x = np.asarray(self.F(x, np.zeros(nu), self.model_params(fixed_values, stage_values[:, k]))).ravel()
            if not np.all(np.isfinite(x)):
                x = w[-1]
            w += [np.zeros(nu), x]
        return np.concatenate(w)

    def model_params(self, fixed_values, stage_values):
        """The model's whole parameter vector from its fixed values and one interval's inputs."""
        p = np.empty(self.fixed_index.size + self.stage_index.size)
        p[self.fixed_index] = fixed_values
        p[self.stage_index] = stage_values
        return p

    def _shift(self, w):
        """The previous solution one interval on, its last (u, x) repeated."""
        return np.r_[w[self.stride:], w[-self.stride:]]   # [x_1, u_1, ..., x_N, u_{N-1}, x_N]

    def solve(self, x_hat, stage_values, fixed_values=None):
        """Solve for the measured state x_hat and the inputs per interval (n_inputs x N);
        returns (u_0, dict with time, iterations, status, success)."""
        x_hat = np.asarray(x_hat, dtype=float).reshape(-1)
        d = np.asarray(stage_values, dtype=float)
        if d.shape != (self.stage_index.size, self.N):
            raise ValueError(f"stage_values must be {self.stage_index.size} x {self.N}, not {d.shape}")
        pf = self.fixed_values if fixed_values is None else np.asarray(fixed_values, dtype=float)
        p = np.r_[x_hat, d.ravel(order="F"), pf]
        if self._w is None:
            args = {"x0": self.initial_guess(x_hat, d, pf)}
        else:
            args = {"x0": self._shift(self._w), "lam_x0": self._shift(self._lam_w),
                    "lam_g0": np.r_[self._lam_g[self.model.nx:], self._lam_g[-self.model.nx:]]}
        t0 = time.perf_counter()
        sol = self.solver(p=p, lbx=self.lbw, ubx=self.ubw, lbg=self.lbg, ubg=self.ubg, **args)
        elapsed = time.perf_counter() - t0
        st = self.solver.stats()
        self._w = np.asarray(sol["x"]).ravel()
        self._lam_w = np.asarray(sol["lam_x"]).ravel()
        self._lam_g = np.asarray(sol["lam_g"]).ravel()
        self.solve_times.append(elapsed)
        self.iterations.append(int(st.get("iter_count", -1)))
        status = str(st.get("return_status", "unknown"))
        self.statuses.append(status)
        nx, nu = self.model.nx, self.model.nu
        u0 = self._w[nx:nx + nu].copy()
        return u0, {"time_s": elapsed, "iterations": self.iterations[-1], "status": status,
                    "success": bool(st.get("success", False))}

    def predicted(self):
        """The last solution: states (nx x N+1) and controls (nu x N)."""
        nx, nu, s = self.model.nx, self.model.nu, self.stride
        w = self._w
        xs = np.column_stack([w[:nx]] + [w[nx + k * s + nu: nx + (k + 1) * s] for k in range(self.N)])
        us = np.column_stack([w[nx + k * s: nx + k * s + nu] for k in range(self.N)])
        return xs, us
