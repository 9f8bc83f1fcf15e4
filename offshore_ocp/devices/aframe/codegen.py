"""``ocp codegen`` for the A-frame: the MPC's real-time iteration and the drum's limiter
(``limiter.py``, the one ``simulate.mpc_controller`` applies)."""
from .limiter import limiter_function
from .problem import parameters
from .simulate import receding_horizon, scenario


def controller(cfg, qp_solver=None):
    """(RealTimeIteration, limiter Function (x, u) -> command) of the file's MPC."""
    rti = receding_horizon(cfg, "sqp-rti", qp_solver)
    return rti, limiter_function(scenario(cfg), parameters(cfg).drum_radius, rti.layout.nx)
