"""Pseudo-harmonic vessel motion, eq. (10.40) with the series of (10.43) / Table 10.1.

Each of the six degrees of freedom is ``offset + sum_i a_i sin(omega_i t + phase_i)``.
Translations in m, angles in rad, frequencies in rad/s.
"""
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from .transforms import deck_rotation

DOF_NAMES = ("surge", "sway", "heave", "roll", "pitch", "yaw")


def wrap_phase(phase):
    """Phases (rad) wrapped into [-pi, pi], the same sines."""
    return np.angle(np.exp(1j * np.asarray(phase, dtype=float)))


@dataclass(frozen=True)
class HarmonicSeries:
    """``offset + sum a_i sin(omega_i t + phase_i)`` for one degree of freedom."""

    offset: float = 0.0
    amplitudes: tuple = ()
    omegas: tuple = ()
    phases: tuple = ()

    def __post_init__(self):
        if not (len(self.amplitudes) == len(self.omegas) == len(self.phases)):
            raise ValueError("amplitudes, omegas and phases must have the same length")

    def __call__(self, t):
        symbolic = isinstance(t, (ca.SX, ca.MX))
        sin = ca.sin if symbolic else np.sin
        t = t if symbolic else np.asarray(t, dtype=float)
        value = self.offset
        for a, w, ph in zip(self.amplitudes, self.omegas, self.phases):
            value = value + a * sin(w * t + ph)
        return value

    @property
    def is_zero(self):
        return self.offset == 0.0 and all(a == 0.0 for a in self.amplitudes)


@dataclass(frozen=True)
class VesselMotion:
    """Six-DOF deck motion; ship-fixed points coincide with inertial ones at rest."""

    surge: HarmonicSeries = field(default_factory=HarmonicSeries)
    sway: HarmonicSeries = field(default_factory=HarmonicSeries)
    heave: HarmonicSeries = field(default_factory=HarmonicSeries)
    roll: HarmonicSeries = field(default_factory=HarmonicSeries)
    pitch: HarmonicSeries = field(default_factory=HarmonicSeries)
    yaw: HarmonicSeries = field(default_factory=HarmonicSeries)

    def dof(self, t):
        """The six DOF values at time t (symbolic or numeric)."""
        return [getattr(self, name)(t) for name in DOF_NAMES]

    def point(self, t, ship_point):
        """Inertial position of a ship-fixed point, r = T_D(t) r' (10.41); t an SX scalar."""
        surge, sway, heave, roll, pitch, yaw = self.dof(t)
        rot = deck_rotation(roll, pitch, yaw)
        return ca.mtimes(rot, ca.DM(ship_point)) + ca.vertcat(surge, sway, heave)

    def point_velocity(self, t, ship_point):
        """Time derivative of :meth:`point`, exact (symbolic differentiation); t an SX scalar."""
        return ca.jacobian(self.point(t, ship_point), t)
