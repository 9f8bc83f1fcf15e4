"""The jib crane drives' own limiter: each drive's acceleration (drum, theta, gamma) clamped
to its rate and acceleration limits, and theta, gamma braked in time to stay within the
element's angle limit (the drum has none), by
:func:`~offshore_ocp.control.drive_limits.clamp_acceleration`. In CasADi operations, so the
one limiter serves the feedforward + PID, the MPC and the generated MPC step."""
import casadi as ca

from ...control.drive_limits import clamp_acceleration
from .drives import limits_by_drive
from .model import STATE_NAMES

# (angle with a limit or None, rate state) of each drive, in the order of the controls
LIMITED = ((None, "drum_speed"), ("theta", "theta_rate"), ("gamma", "gamma_rate"))
LIMIT_KEYS = ("rope_speed", "rope_acceleration", "element_angle_deg", "element_rate_deg_s",
              "element_acceleration_deg_s2")


def drive_limits(cfg, params):
    """[(rate, acceleration)] per drive (drum, theta, gamma) in the drives' own units
    (rad/s, rad/s^2) and the element's angle limit (rad); all must be given."""
    missing = [k for k in LIMIT_KEYS if getattr(cfg.limits, k) is None]
    if missing:
        raise ValueError(f"limits.{missing[0]}: ocp simulate needs the drive limit (null switches it off)")
    lim = limits_by_drive(cfg, params)
    return [(lim[a].rate, lim[a].acceleration) for a in ("drum_angle", "theta", "gamma")], lim["theta"].angle


class DriveLimiter:
    """``limiter(x, u) -> [drum, theta, gamma accelerations]``: ``x`` the states by name,
    ``u`` the three accelerations asked for (symbolic or numbers)."""

    def __init__(self, cfg, params):
        self.limits, self.angle = drive_limits(cfg, params)
        self.period = cfg.closed_loop.period_s

    def __call__(self, x, u):
        return [clamp_acceleration(u[i], x[rate], self.period, rate_max, accel_max,
                                   None if angle is None else x[angle], None if angle is None else self.angle)
                for i, ((angle, rate), (rate_max, accel_max)) in enumerate(zip(LIMITED, self.limits))]

    def function(self):
        """The Function (x_hat, u) -> command on the model's state vector."""
        x, u = ca.SX.sym("x", len(STATE_NAMES)), ca.SX.sym("u", 3)
        command = ca.vertcat(*self({name: x[i] for i, name in enumerate(STATE_NAMES)}, u))
        return ca.Function("mpc_limit", [x, u], [command], ["x_hat", "u"], ["command"])
