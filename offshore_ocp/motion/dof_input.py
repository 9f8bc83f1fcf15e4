"""The vessel's six DOFs as an input: a cubic Hermite curve per interval and DOF.

The 6-DOF counterpart of ``pulley_input.py``, for models that need the deck's rotation
and not only one point's path (the jib crane: its auxiliary element turns with the deck).
Over an interval <0, h> each DOF (surge, sway, heave in m; roll, pitch, yaw in rad) is the
cubic Hermite curve of :mod:`.hermite` through its values and rates at the ends. The
object answers ``dof(t)``, ``point`` and ``point_velocity`` as
:class:`~offshore_ocp.motion.harmonic.VesselMotion` does, so a model takes it in place of
the sea; its 24 symbols become the model's last parameters, and ``rest`` is the vessel
at rest (all DOFs zero), where models put their rest geometry.
"""
import casadi as ca
import numpy as np

from . import hermite
from .transforms import deck_rotation

DOFS = ("surge", "sway", "heave", "roll", "pitch", "yaw")
NAMES = tuple(f"{dof}{end}{kind}" for end in (0, 1) for kind in ("", "_rate") for dof in DOFS)


class DofInput:
    names = NAMES

    def __init__(self, interval):
        self.interval = float(interval)
        if not self.interval > 0:
            raise ValueError("interval must be positive")
        self.symbols = ca.SX.sym("dof_input", len(NAMES))
        self.default_values = np.zeros(len(NAMES))

    def dof(self, t):
        q = self.symbols
        values = hermite.hermite_curve(t, self.interval, q[0:6], q[6:12], q[12:18], q[18:24])
        return [values[i] for i in range(6)]

    def point(self, t, ship_point):
        surge, sway, heave, roll, pitch, yaw = self.dof(t)
        return ca.mtimes(deck_rotation(roll, pitch, yaw), ca.DM(ship_point)) + ca.vertcat(surge, sway, heave)

    def point_velocity(self, t, ship_point):
        return ca.jacobian(self.point(t, ship_point), t)


def interval_inputs(q, q_rate):
    """The inputs of N intervals from the DOFs and their rates at N + 1 nodes ((N+1) x 6
    each, or 6 x (N+1) as ``dof_kinematics`` gives them): shape 24 x N."""
    q = np.asarray(q, dtype=float)
    r = np.asarray(q_rate, dtype=float)
    if q.shape[0] == 6 and q.shape[1] != 6:
        q, r = q.T, r.T
    return hermite.interval_inputs(q, r, len(DOFS))
