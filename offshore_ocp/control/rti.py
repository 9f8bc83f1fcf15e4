"""The real-time iteration (SQP-RTI, Diehl, Bock, Schloeder 2005; acados' ``SQP_RTI``): one
Gauss-Newton SQP iteration of the horizon problem per sample, split in two.

- **Preparation** (before the measurement): linearise the horizon around the previous plan
  shifted by one interval, with the previous motion prediction shifted likewise: the stage
  residuals r and continuity gaps c there, their Jacobians in the plan (J_r, A_k, B_k) and in
  the motion (R_d, G_d), and the Gauss-Newton Hessian 2 J_r^T J_r.
- **Feedback** (when the measurement and the new motion prediction D arrive): r and c
  carried to D to first order (r + R_d dD, c + G_d dD: sparse products, no model run), then
  one QP in the step dw,

      min  1/2 dw^T H dw + (2 J_r^T r)^T dw
      s.t. dx_0 = x_hat - xbar_0,  A_k dx_k + B_k du_k - dx_{k+1} = -c_k,
           w_lo - wbar <= dw <= w_hi - wbar,

  whose first control is applied. The QP's stage structure is kept, so hpipm solves it by a
  Riccati recursion. A QP whose answer is not finite or breaks its own constraints by more
  than ``FEASIBILITY_TOL`` leaves the plan as prepared (the shifted one): its first control
  is applied, as the NLP controller falls back to its last plan.

Every phase is a CasADi Function (``functions``: start, prepare, feedback, fallback), so the
same graphs run in CasADi's virtual machine here and as generated C (``control/codegen.py``).
The controller's memory between samples is explicit: the linearisation point, the QP's
multipliers and the motion prediction, each shifted one interval.
"""
import time

import casadi as ca
import numpy as np

from .horizon import HorizonLayout
from .qp_solvers import OcpStructure, qp_solver_options

FEASIBILITY_TOL = 1e-6


def _shift_columns(M):
    """Columns one on, the last repeated."""
    return ca.horzcat(M[:, 1:], M[:, -1])


PREPARED = ["Jr", "Jg", "H", "r", "c", "Rd", "Gd"]


def rti_functions(layout, residual, qp_solver, qp_max_iter):
    """The start, prepare, feedback and fallback Functions of the RTI on ``layout``, and
    the pieces of feedback (qp_data, the QP solver, finish) to call one by one."""
    model, N, nx, nu, nd, nw = layout.model, layout.N, layout.nx, layout.nu, layout.nd, layout.nw
    nf = layout.fixed_index.size
    cost = model.function("residual", ca.vec(residual))
    # MX around the mapped interval Functions: one copy of the interval's code (and of its
    # Jacobian) called N times, where SX would inline N copies into the generated C. The
    # Python controller evaluates these same graphs: an interior-point QP solver turns a
    # rounding difference in its data into one at its tolerance (measured 2e-5 in the
    # command with the SX-expanded graphs), so only the same graphs give equal commands.
    w, D, pf = ca.MX.sym("w", nw), ca.MX.sym("D", nd, N), ca.MX.sym("pf", nf)
    X, U = layout.split(w)
    P = layout.parameter_matrix(D, pf)
    prepared = _linearisation(layout, cost, X, U, P)
    prepare = ca.Function("mpc_prepare", [w, D, pf], prepared, ["w", "D", "pf"], PREPARED)

    x_hat = ca.MX.sym("x_hat", nx)
    roll = layout.F.mapaccum("rollout", N)(x_hat, ca.DM.zeros(nu, N), P)
    w0 = ca.vertcat(x_hat, ca.vec(ca.vertcat(ca.DM.zeros(nu, N), roll)))
    start = ca.Function("mpc_start", [x_hat, D, pf], [w0], ["x_hat", "D", "pf"], ["w"])

    qp = ca.conic("qp", qp_solver, {"h": prepared[2].sparsity(), "a": prepared[1].sparsity()},
                  qp_solver_options(qp_solver, OcpStructure(N, nx, nu), qp_max_iter))
    feedback, qp_data, finish = _feedback_function(layout, qp, [v.sparsity() for v in prepared])
    return {"start": start, "prepare": prepare, "feedback": feedback, "fallback": _fallback_function(layout),
            "qp_data": qp_data, "qp": qp, "finish": finish}


def _stage_derivatives(layout, cost):
    """SX Function of one interval (x, u, p) -> (F, dF/dx, dF/du, dF/dd, r, dr/dx, dr/du,
    dr/dd), d the motion inputs among p: the blocks the horizon's Jacobians are made of."""
    nx, nu = layout.nx, layout.nu
    x, u, p = ca.SX.sym("x", nx), ca.SX.sym("u", nu), ca.SX.sym("p", layout.n_params)
    f, r = layout.F(x, u, p), cost(0, x, u, p)
    blocks = [f, ca.jacobian(f, x), ca.jacobian(f, u), ca.jacobian(f, p)[:, layout.stage_index.tolist()],
              r, ca.jacobian(r, x), ca.jacobian(r, u), ca.jacobian(r, p)[:, layout.stage_index.tolist()]]
    return ca.Function("stage", [x, u, p], [ca.densify(b) for b in blocks])


def _linearisation(layout, cost, X, U, P):
    """[J_r, J_g, H, r, c, R_d, G_d] of the horizon at (X, U) with the stage parameters P,
    assembled from the intervals' blocks (one mapped SX Function: its code once in C)."""
    N, nx, nu, nd, nw = layout.N, layout.nx, layout.nu, layout.nd, layout.nw
    stage = _stage_derivatives(layout, cost)
    f, A, B, Fd, r, Rx, Ru, Rd = stage.map(N)(X[:, :-1], U, P)
    end = stage(X[:, -1], ca.DM.zeros(nu), P[:, -1])
    nr = r.shape[0]
    blocks = lambda M, width, k: M[:, k * width:(k + 1) * width]
    Jr = ca.diagcat(*[ca.horzcat(blocks(Rx, nx, k), blocks(Ru, nu, k)) for k in range(N)], end[5])
    shift = ca.DM(ca.Sparsity.triplet(N * nx, nw, list(range(N * nx)),
                                      [nx + k * layout.stride + nu + i for k in range(N) for i in range(nx)]),
                  -1.0)                                                  # -x_{k+1} in gap k
    Jg = ca.horzcat(ca.diagcat(*[ca.horzcat(blocks(A, nx, k), blocks(B, nu, k)) for k in range(N)]),
                    ca.MX(N * nx, nx)) + shift
    Rd_all = ca.vertcat(ca.diagcat(*[blocks(Rd, nd, k) for k in range(N)]),
                        ca.horzcat(ca.MX(nr, (N - 1) * nd), end[7]))
    Gd = ca.diagcat(*[blocks(Fd, nd, k) for k in range(N)])
    residuals = ca.vertcat(ca.vec(r), end[4])
    gaps = ca.vec(f - X[:, 1:])
    return [Jr, Jg, 2 * ca.mtimes(Jr.T, Jr), residuals, gaps, Rd_all, Gd]


def _memory_outputs(layout, w, lam_x, lam_a, D):
    """u_0 and the memory for the next sample: the plan, its multipliers and the motion
    one interval on."""
    nx, nu, s = layout.nx, layout.nu, layout.stride
    return [w[nx:nx + nu], w, ca.vertcat(w[s:], w[-s:]), ca.vertcat(lam_x[s:], lam_x[-s:]),
            ca.vertcat(lam_a[nx:], lam_a[-nx:]), _shift_columns(D)]


OUT_NAMES = ["u", "ok", "w", "w_next", "lam_x_next", "lam_a_next", "D_next"]
FEEDBACK_IN = ["x_hat", "D", "wbar", "lam_x", "lam_a", "D_bar"] + PREPARED


def _feedback_function(layout, qp, sparsities):
    """feedback = finish(qp(qp_data(...))): the pieces are Functions of their own so that
    the QP solver's statistics can be read when they are called one by one."""
    nx, N, nd, nw = layout.nx, layout.N, layout.nd, layout.nw
    x_hat, D, D_bar = ca.MX.sym("x_hat", nx), ca.MX.sym("D", nd, N), ca.MX.sym("D_bar", nd, N)
    wbar = ca.MX.sym("wbar", nw)
    lam_x, lam_a = ca.MX.sym("lam_x", nw), ca.MX.sym("lam_a", N * nx)
    Jr, Jg, H, r0, c0, Rd, Gd = prepared = [ca.MX.sym(n, sp) for n, sp in zip(PREPARED, sparsities)]
    dD = ca.vec(D - D_bar)
    r, c = r0 + ca.mtimes(Rd, dD), c0 + ca.mtimes(Gd, dD)
    lo, hi = ca.DM(layout.lbw) - wbar, ca.DM(layout.ubw) - wbar
    lo[:nx] = x_hat - wbar[:nx]
    hi[:nx] = x_hat - wbar[:nx]
    data_in = [x_hat, D, D_bar, wbar, Jr, r0, c0, Rd, Gd]
    qp_data = ca.Function("qp_data", data_in, [2 * ca.mtimes(Jr.T, r), -c, lo, hi],
                          ["x_hat", "D", "D_bar", "wbar", "Jr", "r", "c", "Rd", "Gd"], ["g", "b", "lbx", "ubx"])
    b, dw, lx_qp, la_qp = ca.MX.sym("b", N * nx), ca.MX.sym("dw", nw), ca.MX.sym("lx", nw), ca.MX.sym("la", N * nx)
    lo_in, hi_in, Jg_in = ca.MX.sym("lbx", nw), ca.MX.sym("ubx", nw), ca.MX.sym("Jg", Jg.sparsity())
    worst = ca.mmax(ca.vertcat(ca.fabs(ca.mtimes(Jg_in, dw) - b), lo_in - dw, dw - hi_in, ca.DM(0)))
    ok = ca.logic_and(worst <= FEASIBILITY_TOL, worst == worst)     # NaN compares unequal
    w_new = ca.if_else(ok, wbar + dw, wbar)
    lx, la = ca.if_else(ok, lx_qp, lam_x), ca.if_else(ok, la_qp, lam_a)
    u, *memory = _memory_outputs(layout, w_new, lx, la, D)
    finish = ca.Function("finish", [wbar, D, lam_x, lam_a, Jg_in, b, lo_in, hi_in, dw, lx_qp, la_qp],
                         [u, ok, *memory],
                         ["wbar", "D", "lam_x", "lam_a", "Jg", "b", "lbx", "ubx", "dw", "lx", "la"], OUT_NAMES)
    # pure arithmetic: expanded to SX, which CasADi's virtual machine runs faster; the
    # generated feedback is built from the same expanded Functions
    qp_data, finish = qp_data.expand(), finish.expand()
    g, b_, lo_, hi_ = qp_data(*data_in)
    sol = qp(h=H, g=g, a=Jg, lba=b_, uba=b_, lbx=lo_, ubx=hi_, x0=ca.DM.zeros(nw), lam_x0=lam_x, lam_a0=lam_a)
    outs = finish(wbar, D, lam_x, lam_a, Jg, b_, lo_, hi_, sol["x"], sol["lam_x"], sol["lam_a"])
    feedback = ca.Function("mpc_feedback", [x_hat, D, wbar, lam_x, lam_a, D_bar, *prepared], outs,
                           FEEDBACK_IN, OUT_NAMES)
    return feedback, qp_data, finish


def _fallback_function(layout):
    nx, N, nd, nw = layout.nx, layout.N, layout.nd, layout.nw
    wbar, D = ca.SX.sym("wbar", nw), ca.SX.sym("D", nd, N)
    lam_x, lam_a = ca.SX.sym("lam_x", nw), ca.SX.sym("lam_a", N * nx)
    u, w_out, w_next, lx, la, D_next = _memory_outputs(layout, wbar, lam_x, lam_a, D)
    return ca.Function("mpc_fallback", [wbar, lam_x, lam_a, D], [u, ca.SX(0), w_out, w_next, lx, la, D_next],
                       ["wbar", "lam_x", "lam_a", "D"], OUT_NAMES)


class RealTimeIteration:
    """One SQP-RTI step per sample on the horizon problem of
    :class:`~offshore_ocp.control.mpc.RecedingHorizon` (same arguments, the Hessian always
    Gauss-Newton); ``solve(x_hat, d)`` returns the first control.

    ``qp_solver``: one of :data:`~offshore_ocp.control.qp_solvers.QP_SOLVERS`;
    ``max_step_ms``: the per-step budget: a feedback phase that ends after it is answered by
    the prepared plan's first control (the command a real-time system applies when the
    deadline passes), counted in ``budget_cuts``; the late step is kept as the next
    sample's linearisation point.
    ``functions``: the phases' Functions to evaluate instead of building them (the compiled
    controller's, loaded by ``control/compiled_mpc.py``).
    """

    solver_name = "sqp-rti"
    hessian = "gauss-newton"

    def __init__(self, model, intervals, interval, residual, stage_inputs, steps=1,
                 state_bounds=None, control_bounds=None, qp_solver="hpipm", qp_max_iter=100,
                 max_step_ms=None, functions=None):
        t0 = time.perf_counter()
        self.layout = HorizonLayout(model, intervals, interval, stage_inputs, steps, state_bounds,
                                    control_bounds)
        self.model, self.N, self.h = model, self.layout.N, self.layout.h
        self.fixed_values, self.model_params = self.layout.fixed_values, self.layout.model_params
        self.qp_solver = qp_solver
        if functions is None:
            functions = rti_functions(self.layout, residual, qp_solver, qp_max_iter)
        self.functions = functions
        self.max_step_s = None if max_step_ms is None else max_step_ms / 1e3
        self.options = {"qp_solver": qp_solver, "qp_max_iter": int(qp_max_iter),
                        "max_step_ms": max_step_ms, "feasibility_tol": FEASIBILITY_TOL}
        self.memory = None
        self.qp_log = None                   # a list: each sample's QP appended (the conic's inputs)
        self._w = None
        self.build_time_s = time.perf_counter() - t0
        self.solve_times, self.iterations, self.statuses = [], [], []
        self.preparation_times, self.feedback_times, self.budget_cuts = [], [], 0

    def solve(self, x_hat, stage_values, fixed_values=None):
        """Prepare, then feed back the measured x_hat and the motion per interval
        (nd x N); returns (u_0, dict with times, QP iterations, status, success)."""
        f = self.functions
        x_hat = np.asarray(x_hat, dtype=float).reshape(-1)
        d = self.layout.check_stage_values(stage_values)
        pf = self.fixed_values if fixed_values is None else np.asarray(fixed_values, dtype=float)
        if self.memory is None:
            self.memory = (f["start"](x_hat, d, pf), np.zeros(self.layout.nw), np.zeros(self.N * self.layout.nx), d)
        wbar, lam_x, lam_a, d_bar = self.memory
        t0 = time.perf_counter()
        prepared = f["prepare"](wbar, d_bar, pf)
        t1 = time.perf_counter()
        try:
            out = self._feedback(x_hat, d, wbar, lam_x, lam_a, d_bar, prepared)
        except RuntimeError:                   # a generated QP solver signals its failure by raising
            out = f["fallback"](wbar, lam_x, lam_a, d)
        t2 = time.perf_counter()
        cut = self.max_step_s is not None and t2 - t1 > self.max_step_s
        u, ok, w, w_next, lx, la, d_next = out
        if cut:
            # past the deadline the prepared plan's command is what the drive got; the late
            # step is still the best start for the next sample's preparation
            self.budget_cuts += 1
            u = f["fallback"](wbar, lam_x, lam_a, d)[0]
        self.memory = (w_next, lx, la, d_next)
        self._w = np.asarray(w).ravel()
        success = bool(float(ok)) and not cut
        stats = f["qp"].stats() if self._qp_stats is None else self._qp_stats
        self.preparation_times.append(t1 - t0)
        self.feedback_times.append(t2 - t1)
        self.solve_times.append(t2 - t0)
        self.iterations.append(int(stats.get("iter_count", -1)))
        status = "budget_cut" if cut else ("solved" if success else "qp_failed")
        self.statuses.append(status)
        return np.asarray(u).ravel(), {"time_s": t2 - t1, "preparation_s": t1 - t0,
                                       "iterations": self.iterations[-1], "status": status,
                                       "success": success, "budget_cut": cut, "fell_back": not success}

    def _feedback(self, x_hat, d, wbar, lam_x, lam_a, d_bar, prepared):
        """The feedback phase: in pieces when they are at hand (the QP's statistics kept),
        else the whole generated Function."""
        f = self.functions
        self._qp_stats = {}
        if "qp" not in f:
            return f["feedback"](x_hat, d, wbar, lam_x, lam_a, d_bar, *prepared)
        Jr, Jg, H, r, c, Rd, Gd = prepared
        g, b, lo, hi = f["qp_data"](x_hat, d, d_bar, wbar, Jr, r, c, Rd, Gd)
        qp = {"h": H, "g": g, "a": Jg, "lba": b, "uba": b, "lbx": lo, "ubx": hi, "lam_x0": lam_x, "lam_a0": lam_a}
        if self.qp_log is not None:
            self.qp_log.append({k: ca.DM(v) for k, v in qp.items()})
        sol = f["qp"](x0=0, **qp)
        self._qp_stats = None                # read after the phase's clock stops
        return f["finish"](wbar, d, lam_x, lam_a, Jg, b, lo, hi, sol["x"], sol["lam_x"], sol["lam_a"])

    def predicted(self):
        """The last plan: states (nx x N+1) and controls (nu x N)."""
        return self.layout.trajectories(self._w)
