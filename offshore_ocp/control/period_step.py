"""One controller period of a plant as RK4 substeps with the control held (zero-order
hold), as one Function: the plant half of every sampled-data loop
(:mod:`~offshore_ocp.control.loop_engine`)."""
import casadi as ca

from ..ocp.interval import rk4_interval


def period_step_function(model, period, substeps, jit=False):
    """The SX Function (t0, x0, u, p) -> (xf, xs) of ``substeps`` RK4 steps over one
    controller period with u held; xs (nx x substeps) are the states at the steps' starts."""
    if substeps < 1:
        raise ValueError("substeps must be >= 1")
    t0 = ca.SX.sym("t0")
    x0 = ca.SX.sym("x0", model.nx)
    u = ca.SX.sym("u", model.nu)
    p = ca.SX.sym("p", len(model.p))
    return rk4_interval("period_step", lambda t, x: model.rhs(t, x, u, p), float(period), int(substeps),
                        {"t0": t0, "x0": x0, "u": u, "p": p}, x0, t0, lambda tau, t, x: {"xs": x}, jit=jit)
