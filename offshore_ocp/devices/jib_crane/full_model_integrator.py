"""The flexible jib crane's integrator (``full_model.py``): the average-acceleration Newmark
rule (the trapezoidal rule on q, q': implicit, A-stable, second order, no numerical
dissipation), solved each step by a simplified Newton iteration on q''_{n+1} with the exact
Jacobian of the step residual refreshed every few steps and whenever the iteration slows."""
import time

import casadi as ca
import numpy as np
import scipy.linalg as sla

from ...rfem.newmark import newmark_predictor, newmark_update


class _Buffered:
    """A CasADi function of one dense vector evaluated through preallocated numpy buffers."""

    def __init__(self, f):
        self.f = f
        self.arg = np.zeros(f.size1_in(0))
        self.res = np.zeros(f.size1_out(0) * f.size2_out(0))
        self.bind()

    def bind(self):
        self._buf, self._trigger = self.f.buffer()
        self._buf.set_arg(0, memoryview(self.arg))
        self._buf.set_res(0, memoryview(self.res))

    def __call__(self):
        self._trigger()
        return self.res.copy()


def newmark_functions(crane, s):
    """The average-acceleration step residual in a_{n+1} and its Jacobian (one packed
    input: no call overhead), the equations of motion and the mass matrix."""
    n, a = crane.n, s.a
    hs = ca.SX.sym("h")
    qp, vp = ca.SX.sym("qp", n), ca.SX.sym("vp", n)
    q1, v1 = newmark_update(qp, vp, a, hs)
    En_step = ca.substitute(s.En, ca.vertcat(s.q, s.v), ca.vertcat(q1, v1))
    packed = ca.vertcat(a, qp, vp, hs, s.base, s.drv, s.par)
    crane._residual = _Buffered(ca.Function("residual", [packed], [ca.cse(En_step)]))
    crane._jacobian = _Buffered(ca.Function("jacobian", [packed], [ca.cse(ca.jacobian(En_step, a))]))
    crane._eom = ca.Function("eom", [s.q, s.v, a, s.base, s.drv, s.par], [s.En])
    crane._mass = ca.Function("mass", [s.q, s.base, s.par], [ca.jacobian(s.En, a)])


def integrate(crane, base, drv, h, start, every, tol, max_iter, refresh_every):
    """Step the crane from ``start`` = (q, v, a) over the base motion and drive commands
    ``base`` (steps + 1, 18) and ``drv`` (steps + 1, 10) at step h: the states recorded every
    ``every`` steps and at the last ({step: (q, v, a)}), and the iteration's statistics. The
    Newton iteration stops when the correction moves q_{n+1} by at most ``tol``."""
    q, v, a = start
    n_steps = base.shape[0] - 1
    rec = {0: (q.copy(), v.copy(), a.copy())}
    res_f, jac_f = crane._residual, crane._jacobian
    n = crane.n
    x = res_f.arg                                # packed input [a, qp, vp, h, base, drv, par]
    jac_f.arg = x
    jac_f.bind()
    x[3 * n] = h
    x[3 * n + 29:] = crane._par()
    a1, qp, vp = x[:n], x[n:2 * n], x[2 * n:3 * n]
    bk, dk = x[3 * n + 1:3 * n + 19], x[3 * n + 19:3 * n + 29]
    lu, since, total_it, refreshes, max_it_used = None, 10**9, 0, 0, 0
    t_wall = time.perf_counter()
    for k in range(1, n_steps + 1):
        qp[:], vp[:] = newmark_predictor(q, v, a, h)
        bk[:], dk[:] = base[k], drv[k]
        a1[:] = a
        converged = False
        for attempt in range(2):
            if attempt == 1:
                a1[:] = a                    # start again from the predictor, fresh Jacobian
            if lu is None or since >= refresh_every or attempt == 1:
                lu = sla.lu_factor(jac_f().reshape(n, n, order="F"), check_finite=False)
                since, refreshes = 0, refreshes + 1
            for it in range(1, max_iter + 1):  # noqa: B007 -- the count is read after the loop
                da = sla.lu_solve(lu, res_f(), check_finite=False)
                a1 -= da
                total_it += 1
                if np.abs(da).max() * h * h / 4 <= tol:      # the step's position change
                    converged = True
                    break
            max_it_used = max(max_it_used, it)
            if converged:
                break
        if not converged:
            raise RuntimeError(f"FlexibleJibCrane: Newton iteration did not converge at t = {k * h:.4f} s")
        since += 1
        if it > 6:
            since = refresh_every           # slowing down: refresh before the next step
        a = a1.copy()
        q, v = newmark_update(qp, vp, a, h)
        if k % every == 0 or k == n_steps:
            rec[k] = (q.copy(), v.copy(), a.copy())
    stats = {"time_step_s": h, "steps": n_steps, "wall_s": time.perf_counter() - t_wall,
             "newton_iterations_per_step": total_it / n_steps,
             "jacobian_refreshes": refreshes, "max_iterations_in_a_step": max_it_used}
    return rec, stats
