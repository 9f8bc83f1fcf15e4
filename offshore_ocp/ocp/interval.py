"""One interval of fixed-step classical RK4 as an SX Function, built in one place.

:func:`rk4_interval` is the builder: ``steps`` RK4 steps over <t0, t0 + h>, with
whatever is to be sampled at each step's start put side by side. Its users:

- :func:`build_interval`, the shooting interval of the OCP transcriptions, with the
  objective as a quadrature (an extra state):

      interval(x0, t0, w, p) -> (xf, q, g, e, xs, us, u_end, r)

  xf the state at the interval's end, q the integral objective over it, g the path
  constraints and e the peak-objective expressions at the start of each RK4 step, xs/us
  the states and controls there, u_end the control at the interval's end, r the
  least-squares residuals there (their Jacobian gives the Gauss-Newton Hessian). Built
  once and ``map``-ed (multiple shooting) or ``mapaccum``-ed (single shooting) over all
  intervals.
- the MPC's prediction model and the closed loops' plant step, with the control held.
"""
import casadi as ca

JIT = {"jit": True, "compiler": "shell", "jit_options": {"flags": ["-O1"]}}


def rk4_step(f, t, x, dt):
    """One classical RK4 step for x' = f(t, x)."""
    k1 = f(t, x)
    k2 = f(t + dt / 2, x + dt / 2 * k1)
    k3 = f(t + dt / 2, x + dt / 2 * k2)
    k4 = f(t + dt, x + dt * k3)
    return x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


def rk4_interval(name, rhs, h, steps, inputs, x0, t0=0.0, at_step=None, outputs=None, jit=False):
    """SX Function ``name`` of ``steps`` classical RK4 steps of x' = rhs(t, x) from x0 over
    <t0, t0 + h>.

    ``inputs``: {name: SX symbol}, the Function's inputs in their order (x0, and t0 when
    the interval's start time is symbolic, and what ``rhs`` depends on).
    ``at_step(tau, t, x)`` -> {name: SX column}: what to sample at each step's start
    (tau = t - t0), one column per step.
    ``outputs(xf, sampled)`` -> {name: SX}: the Function's outputs from the end state and
    the sampled rows; default xf, then the sampled ones.
    ``jit``: compile the Function (and its derivatives) with the system C compiler.
    """
    dt = h / steps
    x, columns = x0, {}
    for j in range(steps):
        tau = j * dt
        t = t0 + tau
        for key, value in (at_step(tau, t, x) if at_step else {}).items():
            columns.setdefault(key, []).append(value)
        x = rk4_step(rhs, t, x, dt)
    sampled = {key: ca.horzcat(*values) for key, values in columns.items()}
    out = outputs(x, sampled) if outputs else {"xf": x, **sampled}
    return ca.Function(name, list(inputs.values()), list(out.values()), list(inputs), list(out),
                       JIT if jit else {})


def build_interval(model, control_law, local_size, h, steps, integrand, path, peaks, residuals,
                   jit=False):
    """The shooting interval Function (module docstring).

    control_law(t0, tau, w) -> u (SX column), integrand/path/peaks/residuals: Functions of
    (t, x, u, p).
    jit=True compiles it (and its derivatives) with the system C compiler: solves get
    several times faster, the build takes seconds longer.
    """
    x0 = ca.SX.sym("x0", model.nx)
    t0 = ca.SX.sym("t0")
    w = ca.SX.sym("w", local_size)
    p = ca.SX.sym("p", len(model.p))

    def augmented(t, z):
        x = z[:-1]
        u = control_law(t0, t - t0, w)
        return ca.vertcat(model.rhs(t, x, u, p), integrand(t, x, u, p))

    def at_step(tau, t, z):
        x = z[:-1]
        u = control_law(t0, tau, w)
        g, e, r = path(t, x, u, p), peaks(t, x, u, p), residuals(t, x, u, p)
        return {"g": g, "e": e, "r": r, "xs": x, "us": u}

    def outputs(zf, s):
        return {"xf": zf[:-1], "q": zf[-1], "g": s["g"], "e": s["e"], "xs": s["xs"], "us": s["us"],
                "u_end": control_law(t0, h, w), "r": s["r"]}

    return rk4_interval("interval", augmented, h, steps, {"x0": x0, "t0": t0, "w": w, "p": p},
                        ca.vertcat(x0, 0), t0, at_step, outputs, jit)

