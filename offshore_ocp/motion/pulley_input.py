"""The pulley's motion as an input: a cubic Hermite curve per interval.

A receding-horizon controller does not know the sea; it gets the pulley's motion as
numbers (measured by a motion reference unit, or predicted from it). The form it passes
them in is the pulley's position and velocity at both ends of an interval <0, h>, the
cubic Hermite curve of :mod:`.hermite` (0.1 s of a 9 s sea: under 1e-6 of the motion
amplitude). The plant takes the same form from the exact
kinematics at its controller samples, so plant and controller differ only where they
are meant to (parameters, prediction, delay).

Everything else of the frame moves in translation with the pulley: the A-frame model
uses the drum centre only through |HS| and (r_S - r_H).(v_S - v_H), which a rigid
body's rotation does not change.
"""
import casadi as ca
import numpy as np

from . import hermite

AXES = ("x", "y", "z")
NAMES = tuple(f"pulley{end}_{kind}{a}" for end in (0, 1) for kind in ("", "v") for a in AXES)


class PulleyInput:
    """Symbolic pulley motion over one interval (model time t = tau, local to the interval).

    ``symbols``: the 12 inputs (r_0, v_0, r_1, v_1), named ``NAMES``; ``rest``: the
    pulley's position at rest (the ship-fixed point the model is built for)."""

    names = NAMES

    def __init__(self, rest_pulley, interval):
        self.rest = np.asarray(rest_pulley, dtype=float).reshape(3)
        self.interval = float(interval)
        if not self.interval > 0:
            raise ValueError("interval must be positive")
        self.symbols = ca.SX.sym("pulley_input", len(NAMES))
        self.default_values = np.r_[self.rest, 0, 0, 0, self.rest, 0, 0, 0]

    def _pieces(self):
        q = self.symbols
        return q[0:3], q[3:6], q[6:9], q[9:12]

    def pulley(self, t):
        return hermite.hermite_curve(t, self.interval, *self._pieces())

    def point(self, t, ship_point):
        return ca.DM(np.asarray(ship_point, float).reshape(3)) + self.pulley(t) - ca.DM(self.rest)

    def point_velocity(self, t, ship_point):
        return hermite.hermite_rate(t, self.interval, *self._pieces())


def interval_inputs(position, velocity):
    """The inputs of N intervals from the pulley's position and velocity at the N + 1
    nodes (arrays (N+1) x 3): shape 12 x N."""
    return hermite.interval_inputs(position, velocity, len(AXES))


def motion_inputs(motion):
    """([symbols], [values at rest]) of a motion given as inputs (:class:`PulleyInput`,
    ``DofInput``), or ([], []) for a motion of time: appended to a Function's arguments
    and to its call, the same code serves both."""
    symbols = getattr(motion, "symbols", None)
    return ([], []) if symbols is None else ([symbols], [motion.default_values])
