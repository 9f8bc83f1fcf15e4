"""``ocp codegen`` for the A-frame: the MPC's real-time iteration and the drum's limiter
(speed window, then acceleration limit: ``simulate.mpc_controller``'s limiter)."""
import casadi as ca

from .heave_pid import clamp_acceleration_expr
from .model import STATE_NAMES
from .problem import parameters
from .simulate import receding_horizon, scenario


def controller(cfg, qp_solver=None):
    """(RealTimeIteration, limiter Function (x, u) -> command) of the file's MPC."""
    rti = receding_horizon(cfg, "sqp-rti", qp_solver)
    sc, r = scenario(cfg), parameters(cfg).drum_radius
    x, u = ca.SX.sym("x", rti.layout.nx), ca.SX.sym("u", rti.layout.nu)
    command = clamp_acceleration_expr(u[0], x[STATE_NAMES.index("drum_speed")], sc.period_s,
                                      sc.speed_max / r, sc.accel_max / r)
    return rti, ca.Function("mpc_limit", [x, u], [command], ["x_hat", "u"], ["command"])
