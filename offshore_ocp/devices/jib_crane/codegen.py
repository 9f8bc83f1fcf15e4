"""``ocp codegen`` for the jib crane: the MPC's real-time iteration and the three drives'
limiter (``simulate.limiter_for``, written symbolically in ``symbolic_limiter.py``)."""
import casadi as ca

from .model import STATE_NAMES
from .simulate import models, receding_horizon
from .symbolic_limiter import SymbolicLimiter


def controller(cfg, qp_solver=None):
    """(RealTimeIteration, limiter Function (x, u) -> command) of the file's MPC."""
    model, _, nominal, _ = models(cfg)
    rti = receding_horizon(cfg, model, nominal, "sqp-rti", qp_solver)
    x, u = ca.SX.sym("x", rti.layout.nx), ca.SX.sym("u", rti.layout.nu)
    states = {name: x[i] for i, name in enumerate(STATE_NAMES)}
    command = ca.vertcat(*SymbolicLimiter(cfg, nominal)(states, u))
    return rti, ca.Function("mpc_limit", [x, u], [command], ["x_hat", "u"], ["command"])
