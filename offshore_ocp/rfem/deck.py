"""Numeric deck kinematics for full models: position, rotation, and their rates in time.

From a :class:`~offshore_ocp.motion.VesselMotion` (T_D(t) of (10.41)) this samples, at
given times, the deck origin's position, velocity and acceleration (inertial), the rotation
matrix R, and the deck's angular velocity and acceleration expressed in deck axes
(R' = R [omega]_x). Everything is differentiated symbolically by CasADi, then evaluated
at all times at once.
"""
import casadi as ca
import numpy as np

from ..motion import deck_rotation


def deck_kinematics(motion, times):
    """dict of arrays over ``times``: p, v, a (n x 3), R (n x 3 x 3), omega, alpha (n x 3, deck axes)."""
    t = ca.SX.sym("t")
    surge, sway, heave, roll, pitch, yaw = motion.dof(t)
    p = ca.vertcat(surge, sway, heave)
    R = deck_rotation(roll, pitch, yaw)
    v = ca.jacobian(p, t)
    a = ca.jacobian(v, t)
    Rdot = ca.reshape(ca.jacobian(ca.vec(R), t), 3, 3)
    W = ca.mtimes(R.T, Rdot)                       # [omega]_x in deck axes
    omega = ca.vertcat(W[2, 1], W[0, 2], W[1, 0])
    alpha = ca.jacobian(omega, t)
    f = ca.Function("deck", [t], [p, v, a, ca.vec(R), omega, alpha])
    times = np.asarray(times, dtype=float).reshape(1, -1)
    out = [np.asarray(o) for o in f.map(times.shape[1])(times)]
    n = times.shape[1]
    return {"p": out[0].T, "v": out[1].T, "a": out[2].T,
            "R": out[3].T.reshape(n, 3, 3).transpose(0, 2, 1),
            "omega": out[4].T, "alpha": out[5].T}
