"""The vessel's swaying in an irregular sea: its pitch as a sum of K harmonic components.

The reel model's swaying angle ``psi`` is the vessel's rotation in the lay plane: (x, z)
with x towards the bow and z up, ``psi`` counter-clockwise, so ``psi > 0`` lifts the bow
and lowers the ramp tip, which sits aft of and above the rotation centre (:mod:`.reel`).
That rotation is the vessel's **pitch**: about the starboard axis, positive bow up, in the
MSS frame (x forward, y starboard, z down) and in the project frame alike
(:data:`~offshore_ocp.motion.rao.MSS_TO_PROJECT` keeps its sign). In an irregular sea it is
the pitch response of the vessel's RAO table to a JONSWAP sea
(:func:`~offshore_ocp.motion.irregular.irregular_sea`, the same draw as every other device's
``vessel.sea_state`` for the same Hs, Tp, heading and seed), in sine form::

    psi(t) = r(t) sum_k a_k sin(w_k t + phi_k)

with ``a_k`` [rad], ``w_k`` [rad/s], ``phi_k`` [rad] and the ramp ``r`` of
:func:`~.reel.wave_ramp` (applied by :func:`~.reel.ramped`). One component ``a = A``,
``w = 2 pi / T``, ``phi = 0`` is the harmonic swaying ``A r(t) sin(2 pi t / T)`` of the
document.

What it leaves out: the reel model knows only the rotation, so the heave, surge and sway
of the rotation centre do not move the ramp tip, and the pitch is that of the RAO table's
reference point, taken as the reel model's rotation centre.

The components sit in the model's parameter vector, padded with zero amplitudes to a fixed
K, so one compiled loop runs many seas (:meth:`~.reel.ReelLay.parameters`).
"""
from dataclasses import dataclass

import casadi as ca
import numpy as np

from ...motion.irregular import irregular_sea


@dataclass(frozen=True, eq=False)
class SwayingComponents:
    """``sum_k a_k sin(w_k t + phi_k)``: amplitudes [rad], frequencies [rad/s], phases [rad]."""

    amplitude: np.ndarray
    omega: np.ndarray
    phase: np.ndarray

    def __post_init__(self):
        for name in ("amplitude", "omega", "phase"):
            object.__setattr__(self, name, np.asarray(getattr(self, name), float).reshape(-1))
        if not self.amplitude.size == self.omega.size == self.phase.size:
            raise ValueError("amplitude, omega and phase must have the same length")

    @classmethod
    def harmonic(cls, amplitude_deg, period_s):
        """The document's ``A sin(2 pi t / T)`` as one component."""
        return cls([np.radians(amplitude_deg)], [2.0 * np.pi / period_s], [0.0])

    def __len__(self):
        return int(self.amplitude.size)

    @property
    def std(self):
        """Standard deviation of the unramped sum, ``sqrt(sum a^2 / 2)`` [rad]."""
        return float(np.sqrt(np.sum(self.amplitude ** 2) / 2.0))

    def parameters(self, k):
        """``[a_1..a_K, w_1..w_K, phi_1..phi_K]``, padded with zero components to ``k``."""
        if len(self) > k:
            raise ValueError(f"{len(self)} swaying components do not fit the model's {k}")
        pad = np.zeros(k - len(self))
        return np.concatenate([self.amplitude, pad, self.omega, pad, self.phase, pad])


def pitch_components(hs, tp, heading_deg, seed, n_components, gamma=None, rao=None):
    """The vessel's pitch in the sea (Hs [m], Tp [s], heading [deg, MSS: 180 head sea],
    seed), as :class:`SwayingComponents` (at most ``n_components``: those above the RAO
    table's last frequency are dropped); ``rao`` as
    :func:`~offshore_ocp.motion.irregular.irregular_sea` takes it (None: the shipped vessel)."""
    sea = irregular_sea(hs, tp, heading_deg, seed, n_components=n_components, gamma=gamma, rao=rao)
    pitch = sea.motion.pitch
    return SwayingComponents(pitch.amplitudes, pitch.omegas, pitch.phases)


def swaying_sum(t, amplitude, omega, phase):
    """(S, S', S'') of ``S = sum a sin(w t + phi)``, unramped; ``amplitude``, ``omega`` and
    ``phase`` CasADi columns, or numpy arrays with a scalar ``t``."""
    symbolic = any(isinstance(v, (ca.SX, ca.MX)) for v in (t, amplitude, omega, phase))
    m, total = (ca, ca.sum1) if symbolic else (np, np.sum)
    arg = omega * t + phase
    s, c = m.sin(arg), m.cos(arg)
    return (total(amplitude * s), total(amplitude * omega * c),
            -total(amplitude * omega ** 2 * s))
