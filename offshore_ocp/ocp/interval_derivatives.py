"""The constraint Jacobian and the exact Lagrangian Hessian of the multiple-shooting NLP,
assembled interval by interval from SX derivatives of one interval.

f and g reach the intervals only through their outputs Y_k = (xf, q, g, e)_k, and are
linear in them (continuity X_{k+1} - xf_k, the integral's sum of q_k, path bounds on g_k,
the peak epigraph s -+ e_k). What is not linear (the terminal cost, the path bounds at
the horizon's end, a drive-given start) is an explicit function of z, small and outside
the map. With v_k = (x_k, w_k) the interval's states and drive values and A = dv/dz
(constant: every drive is linear in its parameters):

    dg/dz    = dg/dz|_Y + (dg/dY) blkdiag(dY_k/dv_k) A,
    d2L/dz2  = d2L/dz2|_Y + A^T blkdiag(d2 (c_k^T Y_k)/dv_k^2) A,   c_k = dL/dY_k,

for L = sigma f + lam^T g; dg/dY and c are constant in z. Each block is one SX Function
of one interval, mapped over N: one pass of the SX machine per interval, where CasADi's
derivatives of the MX NLP sweep through the mapped Function once per colour of the
matrix's sparsity.

:func:`interval_derivatives` returns None where an assumption does not hold (an output
the NLP is not linear in, a drive not linear in theta); the transcription then keeps
CasADi's own derivatives, which are exact too.
"""
from dataclasses import dataclass

import casadi as ca
import numpy as np

from .compile_cache import compiled
from .derivatives import gauss_newton_lagrangian, hessian_function

HELD = ("xf", "q", "g", "e")


def stacked_outputs(F, x0, t0, w, p):
    """One interval's held outputs stacked in one column (each output's vec in turn)."""
    out = dict(zip(F.name_out(), F(x0, t0, w, p)))
    return ca.vertcat(*(ca.vec(out[name]) for name in HELD))


def interval_symbols(F):
    return [ca.SX.sym(F.name_in(i), F.sparsity_in(i)) for i in range(4)]


def interval_jacobian(F):
    """SX Function (x0, t0, w, p) -> (Y, dY/dv), v = (x0, w), of one interval."""
    x0, t0, w, p = interval_symbols(F)
    Y = stacked_outputs(F, x0, t0, w, p)
    return ca.Function("interval_jacobian", [x0, t0, w, p], [Y, ca.jacobian(Y, ca.vertcat(x0, w))])


def interval_gradient(F):
    """SX Function (x0, t0, w, p, c) -> (Y, d (c^T Y)/dv) of one interval."""
    x0, t0, w, p = interval_symbols(F)
    Y = stacked_outputs(F, x0, t0, w, p)
    c = ca.SX.sym("c", Y.numel())
    return ca.Function("interval_gradient", [x0, t0, w, p, c], [Y, ca.gradient(ca.dot(c, Y), ca.vertcat(x0, w))])


def interval_curvature(F):
    """SX Function (x0, t0, w, p, c) -> d2 (c^T Y)/dv2 of one interval."""
    x0, t0, w, p = interval_symbols(F)
    Y = stacked_outputs(F, x0, t0, w, p)
    c = ca.SX.sym("c", Y.numel())
    return ca.Function("interval_curvature", [x0, t0, w, p, c], [ca.hessian(ca.dot(c, Y), ca.vertcat(x0, w))[0]])


def interval_gauss_newton(F, dt):
    """SX Function (x0, t0, w, p) -> 2 dt J^T J, J = d vec(r)/dv, of one interval's
    least-squares residuals r (one column per RK4 step)."""
    x0, t0, w, p = interval_symbols(F)
    r = dict(zip(F.name_out(), F(x0, t0, w, p)))["r"]
    J = ca.jacobian(ca.vec(r), ca.vertcat(x0, w))
    return ca.Function("interval_gauss_newton", [x0, t0, w, p], [2.0 * dt * ca.mtimes(J.T, J)])


def block_diagonal(mapped, block, intervals):
    """The N blocks a mapped Function put side by side, as one block-diagonal matrix
    (column by column the nonzeros come in the same order)."""
    return ca.sparsity_cast(mapped, ca.diagcat(*[block] * intervals))


def constant(z, expr):
    """expr (an MX of z) as a DM, or None when it depends on z."""
    if ca.depends_on(expr, z):
        return None
    return ca.Function("constant", [z], [expr])(np.zeros(z.numel()))


def mapped(f, intervals, threads):
    return f.map(intervals, "thread", threads) if threads > 1 else f.map(intervals)


@dataclass
class IntervalDerivatives:
    """What the derivatives are assembled from (built by :func:`interval_derivatives`)."""

    ms: object                  # the MultipleShooting
    held: object                # MX (n_Y x N): placeholders for the intervals' outputs
    A: object                   # DM: dv/dz
    dg_dY: object               # DM: dg/dY (vec of held)
    c: object                   # MX of (lam_f, lam_g): dL/dY, n_Y x N
    sigma: object
    lam: object
    compile: object = None      # Function -> Function: compiled (solver.jit) or as it is

    def pieces(self, Y):
        """The held outputs (xf, q, g, e) in the mapped Function's shapes from Y (n_Y x N)."""
        F, N, out, start = self.ms.F, self.ms.ocp.intervals, [], 0
        for name in HELD:
            sp = F.sparsity_out(name)
            n = sp.numel()
            out.append(ca.reshape(Y[start:start + n, :], sp.size1(), sp.size2() * N))
            start += n
        return out

    def inputs(self):
        ms = self.ms
        return ms.X[:, :-1], ms.t0, ms.W, ms.P

    def jac_g(self):
        """nlp_jac_g: (z, p) -> (g, dg/dz); g from the same pass as its Jacobian."""
        ms, N = self.ms, self.ms.ocp.intervals
        f = self.compile(interval_jacobian(ms.F))
        Y, J = mapped(f, N, ms.threads)(*self.inputs())
        direct = ca.substitute(ca.jacobian(self.constraints(self.held), ms.z), self.held, ca.MX.zeros(self.held.shape))
        g = self.constraints(Y)
        jac = direct + ca.mtimes([self.dg_dY, block_diagonal(J, f.sparsity_out(1), N), self.A])
        return ca.Function("nlp_jac_g", [ms.z, ms.p], [g, jac], ["x", "p"], ["g", "jac_g_x"])

    def grad_f(self):
        """nlp_grad_f: (z, p) -> (f, df/dz); f from the same pass as its gradient."""
        ms, N = self.ms, self.ms.ocp.intervals
        f_held = ms.objective(self.pieces(self.held)[1])
        c_f = ca.reshape(ca.gradient(f_held, ca.vec(self.held)), self.held.shape)
        Y, G = mapped(self.compile(interval_gradient(ms.F)), N, ms.threads)(*self.inputs(), c_f)
        zero = ca.MX.zeros(self.held.shape)
        f = ms.objective(self.pieces(Y)[1])
        grad = ca.substitute(ca.gradient(f_held, ms.z), self.held, zero) + ca.mtimes(self.A.T, ca.vec(G))
        return ca.Function("nlp_grad_f", [ms.z, ms.p], [f, grad], ["x", "p"], ["f", "grad_f_x"])

    def hess_lag(self, upper=True):
        """nlp_hess_l: (z, p, lam_f, lam_g) -> d2L/dz2, its upper triangle (IPOPT's) or
        the whole symmetric matrix (sqpmethod's)."""
        ms, N = self.ms, self.ms.ocp.intervals
        f = self.compile(interval_curvature(ms.F))
        blocks = mapped(f, N, ms.threads)(*self.inputs(), self.c)
        L = self.lagrangian()
        explicit = ca.substitute(ca.hessian(L, ms.z)[0], self.held, ca.MX.zeros(self.held.shape))
        H = explicit + ca.mtimes([self.A.T, block_diagonal(blocks, f.sparsity_out(0), N), self.A])
        return hessian_function(ms.z, ms.p, self.sigma, self.lam, H, upper)

    def gauss_newton(self, rest, dt, curvature=None, upper=True):
        """nlp_hess_l of the generalized Gauss-Newton Hessian: sigma (A^T blkdiag(2 dt J_k^T
        J_k) A + the Hessian of ``rest``, the objective's non-integral terms) [+
        curvature(lam_g)]."""
        ms, N = self.ms, self.ms.ocp.intervals
        f = self.compile(interval_gauss_newton(ms.F, dt))
        blocks = mapped(f, N, ms.threads)(*self.inputs())
        H_residuals = ca.mtimes([self.A.T, block_diagonal(blocks, f.sparsity_out(0), N), self.A])
        H = gauss_newton_lagrangian(H_residuals, rest, ms.z, self.sigma, self.lam, curvature)
        return hessian_function(ms.z, ms.p, self.sigma, self.lam, H, upper)

    def constraints(self, Y):
        xf, _, g, e = self.pieces(Y)
        return self.ms.constraints(xf, g, e)[0]

    def lagrangian(self):
        q = self.pieces(self.held)[1]
        return self.sigma * self.ms.objective(q) + ca.dot(self.lam, self.constraints(self.held))


def interval_derivatives(ms, jit=False):
    """The :class:`IntervalDerivatives` of a MultipleShooting (its z, X, W, P, F (SX),
    threads, ``objective`` and ``constraints`` builders), or None when the structure does
    not hold; ``jit``: the interval derivatives compiled (``compile_cache.py``)."""
    F, N, z = ms.F, ms.ocp.intervals, ms.z
    n_Y = sum(F.sparsity_out(name).numel() for name in HELD)
    held = ca.MX.sym("held", n_Y, N)
    A = constant(z, ca.jacobian(ca.vec(ca.vertcat(ms.X[:, :-1], ms.W)), z))
    if A is None:
        return None
    d = IntervalDerivatives(ms, held, A, None, None, ca.MX.sym("lam_f"), None, compiled if jit else (lambda f: f))
    g_held, f_held = d.constraints(held), ms.objective(d.pieces(held)[1])
    d.lam = ca.MX.sym("lam_g", g_held.numel())
    dg_dY = ca.jacobian(g_held, ca.vec(held))
    c = ca.gradient(d.lagrangian(), ca.vec(held))
    if any(ca.depends_on(m, v) for m in (dg_dY, c) for v in (z, held, ms.p)):
        return None
    if ca.depends_on(ca.jacobian(g_held, z), held) or ca.depends_on(ca.gradient(f_held, z), held):
        return None
    d.dg_dY = ca.Function("dg_dY", [], [dg_dY])()["o0"]
    d.c = ca.reshape(c, n_Y, N)
    return d
