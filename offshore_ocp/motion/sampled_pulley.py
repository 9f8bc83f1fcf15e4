"""The pulley's motion over an OCP's whole horizon as numbers per interval.

An irregular sea is a sum of about a thousand sines; carried symbolically, every shooting
interval's Function would hold them all. Sampled instead, each interval gets the pulley's
position and velocity at its two ends (the cubic Hermite curve of
:mod:`.pulley_input`, h^4 max|r''''| / 384 inside: under 1e-6 of the motion for 0.1 s of
a 9 s sea) and its start time, as parameters of that interval; the model's time stays the
OCP's own, and the curve is evaluated at tau = t - t_start.
"""
import casadi as ca
import numpy as np

from .hermite import with_interval_starts
from .irregular import point_kinematics
from .pulley_input import NAMES, PulleyInput, interval_inputs


class SampledPulleyMotion(PulleyInput):
    """A :class:`PulleyInput` on the OCP's time: its 13 symbols are the interval's start
    time, then the Hermite curve's 12 inputs."""

    names = ("interval_start",) + NAMES

    def __init__(self, rest_pulley, interval):
        super().__init__(rest_pulley, interval)
        self.start = ca.SX.sym("interval_start")
        self.curve = self.symbols
        self.symbols = ca.vertcat(self.start, self.curve)
        self.default_values = np.r_[0.0, self.default_values]

    def _pieces(self):
        q = self.curve
        return q[0:3], q[3:6], q[6:9], q[9:12]

    def pulley(self, t):
        return super().pulley(t - self.start)

    def point_velocity(self, t, ship_point):
        return super().point_velocity(t - self.start, ship_point)


def sampled_values(motion, ship_point, grid):
    """The 13 x N inputs of the N intervals of ``grid`` (the N + 1 node times): each
    interval's start time and the point's position and velocity at its ends, from the
    exact kinematics of the vessel ``motion``."""
    grid = np.asarray(grid, dtype=float)
    r, v, _ = point_kinematics(motion, grid, ship_point)
    return with_interval_starts(grid, interval_inputs(r, v))
