"""``ocp codegen`` for the jib crane: the MPC's real-time iteration and the three drives'
limiter (``limiter.py``)."""
from .limiter import DriveLimiter
from .simulate import models, receding_horizon


def controller(cfg, qp_solver=None):
    """(RealTimeIteration, limiter Function (x, u) -> command) of the file's MPC."""
    model, _, nominal, _ = models(cfg)
    rti = receding_horizon(cfg, model, nominal, "sqp-rti", qp_solver)
    return rti, DriveLimiter(cfg, nominal).function()
