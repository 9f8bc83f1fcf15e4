"""The drum's limiter (``control/drive_limits.py``): the drum acceleration clamped to the
rope speed window, then to the rope acceleration limit, both in drum terms."""
import casadi as ca

from ...control.drive_limits import clamp_acceleration
from .model import STATE_NAMES


def drum_limits(scenario, drum_radius):
    """(drum speed limit rad/s, drum acceleration limit rad/s^2) of the scenario's rope limits."""
    return scenario.speed_max / drum_radius, scenario.accel_max / drum_radius


def limiter_function(scenario, drum_radius, nx=None):
    """Function (x_hat, u) -> command, the MPC's limiter on its state estimate."""
    x, u = ca.SX.sym("x", len(STATE_NAMES) if nx is None else nx), ca.SX.sym("u", 1)
    speed_max, accel_max = drum_limits(scenario, drum_radius)
    command = clamp_acceleration(u[0], x[STATE_NAMES.index("drum_speed")], scenario.period_s, speed_max, accel_max)
    return ca.Function("mpc_limit", [x, u], [command], ["x_hat", "u"], ["command"])
