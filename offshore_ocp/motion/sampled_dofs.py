"""The vessel's six DOFs over an OCP's whole horizon as numbers per interval.

An irregular sea is a sum of a few hundred sines per DOF; carried symbolically, every
shooting interval's Function would hold all of them. Sampled instead, each interval gets
the DOFs and their rates at its two ends (the cubic Hermite curve of :mod:`.dof_input`,
h^4 max|q''''| / 384 inside: about 1e-8 of the motion for 0.05 s of a 9 s sea) and its
start time, as parameters of that interval; the model's time stays the OCP's own, and the
curve is evaluated at tau = t - t_start. The 6-DOF counterpart of :mod:`.sampled_pulley`,
for models the deck's rotation moves (the jib crane).
"""
import casadi as ca
import numpy as np

from .dof_input import NAMES, DofInput, interval_inputs
from .hermite import with_interval_starts
from .irregular import dof_kinematics


class SampledDofMotion(DofInput):
    """A :class:`DofInput` on the OCP's time: its 25 symbols are the interval's start time,
    then the Hermite curve's 24 inputs.

    ``at_start``: the first interval's 25 values, the model's default parameters; a model
    built around its motion at t = 0 is then built around the vessel's pose at the OCP's
    start, as it is for the motion of time (default: the vessel at rest)."""

    names = ("interval_start",) + NAMES

    def __init__(self, interval, at_start=None):
        super().__init__(interval)
        self.curve = DofInput(interval)        # the curve on the interval's own time tau
        self.start = ca.SX.sym("interval_start")
        self.symbols = ca.vertcat(self.start, self.curve.symbols)
        self.default_values = np.zeros(len(self.names)) if at_start is None else np.asarray(at_start, float)
        if self.default_values.shape != (len(self.names),):
            raise ValueError(f"at_start needs the {len(self.names)} values of one interval")

    def dof(self, t):
        return self.curve.dof(t - self.start)


def sampled_dof_values(motion, grid):
    """The 25 x N inputs of the N intervals of ``grid`` (the N + 1 node times): each
    interval's start time and the six DOFs and their rates at its ends, from the exact
    kinematics of the vessel ``motion``."""
    grid = np.asarray(grid, dtype=float)
    q, q_rate, _ = dof_kinematics(motion, grid)
    return with_interval_starts(grid, interval_inputs(q.T, q_rate.T))
