"""One shooting interval as an SX Function: fixed-step RK4 with the objective as a quadrature.

    interval(x0, t0, w, p) -> (xf, q, g, e, xs, us, u_end, r)

xf the state at the interval's end, q the integral objective over it, g the path
constraints and e the peak-objective expressions at the start of each RK4 step, xs/us
the states and controls there, u_end the control at the interval's end, r the
least-squares residuals there (their Jacobian gives the Gauss-Newton Hessian). Built once and ``map``-ed (multiple shooting) or
``mapaccum``-ed (single shooting) over all intervals.
"""
import casadi as ca


def rk4_step(f, t, x, dt):
    """One classical RK4 step for x' = f(t, x)."""
    k1 = f(t, x)
    k2 = f(t + dt / 2, x + dt / 2 * k1)
    k3 = f(t + dt / 2, x + dt / 2 * k2)
    k4 = f(t + dt, x + dt * k3)
    return x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


def build_interval(model, control_law, local_size, h, steps, integrand, path, peaks, residuals,
                   jit=False):
    """SX interval Function.

    control_law(t0, tau, w) -> u (SX column), integrand/path/peaks/residuals: Functions of
    (t, x, u, p).
    jit=True compiles it (and its derivatives) with the system C compiler: solves get
    several times faster, the build takes seconds longer.
    """
    x0 = ca.SX.sym("x0", model.nx)
    t0 = ca.SX.sym("t0")
    w = ca.SX.sym("w", local_size)
    p = ca.SX.sym("p", len(model.p))
    dt = h / steps

    def augmented(t, z):
        x = z[:-1]
        u = control_law(t0, t - t0, w)
        return ca.vertcat(model.rhs(t, x, u, p), integrand(t, x, u, p))

    z = ca.vertcat(x0, 0)
    gs, es, xs, us, rs = [], [], [], [], []
    for j in range(steps):
        t = t0 + j * dt
        x = z[:-1]
        u = control_law(t0, j * dt, w)
        gs.append(path(t, x, u, p))
        es.append(peaks(t, x, u, p))
        rs.append(residuals(t, x, u, p))
        xs.append(x)
        us.append(u)
        z = rk4_step(augmented, t, z, dt)
    u_end = control_law(t0, h, w)
    outputs = [z[:-1], z[-1], ca.horzcat(*gs), ca.horzcat(*es), ca.horzcat(*xs), ca.horzcat(*us), u_end,
               ca.horzcat(*rs)]
    opts = {"jit": True, "compiler": "shell", "jit_options": {"flags": ["-O1"]}} if jit else {}
    return ca.Function("interval", [x0, t0, w, p], outputs,
                       ["x0", "t0", "w", "p"], ["xf", "q", "g", "e", "xs", "us", "u_end", "r"], opts)
