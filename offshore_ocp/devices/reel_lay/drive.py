"""Reel-drive controllers of section 10.4.1: passive brake, active compensation, speed PID.

The document's control system (Fig. 10.34): a frequency converter sets the electric
drive's moment ``M_E`` from a feedback PID on the reel's speed ``omega_E`` plus a
feedforward part computed from the measured vessel motion. What the controller measures
(as on a real reel): the vessel's swaying angle and its rates (a motion reference unit),
the reel speed; it knows the winding radius and, with errors, the reel's inertia and the
ramp-tip geometry (:class:`ControllerKnowledge`). Modes:

* ``"passive"``: no drive, only the operator's constant brake (the reference).
* ``"active"``: feedforward + feedback. The reel is to pay out the ramp tip's motion along
  the pipe, so the speed reference is ``omega_ref = omega0 + s_tip' / r_R`` (``s_tip``: the
  tip's displacement along the pipe from the measured ``psi`` and the *assumed* lever) and
  the feedforward moment supplies the reel's inertia for it and cancels the inertial
  torque of the rotating vessel, ``M_ff = -J_hat (psi'' + s_tip'' / r_R)``
  (from ``J omega' = r_R T - M_brake - M_drive - J psi''`` with ``T = T0``).
  The PID on ``omega_ref - omega`` corrects what the feedforward misses. With the brake
  in the loop the reference never goes below ``min_speed_ratio omega0``: turning the reel
  backwards would flip the friction brake, which then pushes pipe out and would need the
  drive to deliver ``2 r_R T0``, beyond its force limit (a first version without this
  clamp drove the tension negative at 4 deg). Where the clamp acts the reel cannot follow
  the tip and the tension swings: the document's "cannot fully compensate".
* ``"velocity"``: the same PID holding the nominal reel speed ``omega0``, no feedforward.
  It keeps the reel steady while the ramp tip moves along the pipe, so the pipe takes
  that motion as stretch: the tension gets *worse* than passive.

With the all-electric reading (no brake) the drive also supplies the holding moment
``r_R T0`` as a bias. The controller clips its command to the limits it expects from the
measured speed (:func:`~offshore_ocp.models.reel.drive_moment_limits`), with back-calculation
anti-windup (:func:`~offshore_ocp.control.pid.pi_step_expr`, the symbolic form of
:class:`~offshore_ocp.control.pid.PID`); the converter in the plant applies the
limits again with the actual speed.
"""
import math
from dataclasses import dataclass

import casadi as ca

from ...control.pid import pi_step_expr
from .reel import brake_moment, drive_moment_limits

MODES = ("passive", "active", "velocity")
MEASURED = ("psi", "psi_dot", "psi_ddot", "reel_speed", "excess_payout")


@dataclass(frozen=True)
class ControllerKnowledge:
    """What the controller gets wrong: its inertia and ramp lever are the true ones times
    these factors; its measurements arrive ``delay_s`` late."""

    inertia_factor: float = 1.0
    geometry_factor: float = 1.0
    delay_s: float = 0.0

    def describe(self):
        return {"inertia_factor": self.inertia_factor, "geometry_factor": self.geometry_factor,
                "delay_s": self.delay_s}


@dataclass(frozen=True)
class SpeedGains:
    """PI on the reel speed, set from the crossover ``bandwidth`` [rad/s] of the speed
    loop ``J omega' = -M``: ``kp = J_hat w_c``, ``ki = kp w_c / integral_ratio``; and the
    gain [1/s] that turns the pay-out position error (tip along the pipe minus excess
    pay-out) into a speed-reference correction, which keeps the mean pay-out at the lay
    speed when the reference is clamped."""

    bandwidth: float = 2.0
    integral_ratio: float = 4.0
    payout_gain: float = 0.5


class ReelDriveController:
    """The reel-drive law of the loop engine (:mod:`~offshore_ocp.control.loop_engine`), in
    CasADi operations: ``step(t, measurement, state) -> (commanded drive moment, next
    state, log)`` at period ``dt``; its state is the PI integral, its log [omega_ref,
    feedforward, saturated]."""

    n_state = 1

    def __init__(self, lay, mode="active", knowledge=None, gains=None, dt=0.02, M_brake=None,
                 min_speed_ratio=0.15):
        if mode not in MODES:
            raise ValueError(f"mode {mode!r}: expected one of {', '.join(MODES)}")
        self.lay, self.mode, self.dt = lay, mode, float(dt)
        self.knowledge = knowledge or ControllerKnowledge()
        r = lay.reel
        self.inertia = r.inertia * self.knowledge.inertia_factor
        self.aft = r.tip_aft * self.knowledge.geometry_factor
        self.above = r.tip_above * self.knowledge.geometry_factor
        electric = lay.limits.reading == "all-electric"
        self.M_brake = (0.0 if electric else lay.parameters()[0]) if M_brake is None else M_brake
        self.hold = r.radius * lay.T0 if electric else 0.0     # the drive holds the pipe
        self.gains = gains or SpeedGains()
        self.kp = self.inertia * self.gains.bandwidth
        self.ki = self.kp * self.gains.bandwidth / self.gains.integral_ratio
        friction = bool(lay.slip_speed) and not electric
        self.min_speed = min_speed_ratio * lay.omega0 if friction else -math.inf
        self.log_names = ("omega_ref", "feedforward", "saturated")

    def initial_state(self):
        return [0.0]

    def step(self, t, m, state):
        lay, r = self.lay, self.lay.reel
        if self.mode == "passive":
            return 0.0 * t, state, ca.vertcat(lay.omega0, 0.0, 0.0)
        omega_ref, feedforward = lay.omega0, 0.0
        if self.mode == "active":
            s, ds, dds = lay.tip_along(m["psi"], m["psi_dot"], m["psi_ddot"], self.aft, self.above)
            omega_ref = omega_ref + (ds + self.gains.payout_gain * (s - m["excess_payout"])) / r.radius
            clamped = omega_ref < self.min_speed
            omega_ref = ca.fmax(omega_ref, self.min_speed)
            feedforward = -self.inertia * (m["psi_ddot"] + ca.if_else(clamped, 0.0, dds / r.radius))
            if self.M_brake > 0 and lay.slip_speed:   # the brake slips less near standstill
                feedforward += r.radius * lay.T0 - brake_moment(omega_ref, self.M_brake, lay.slip_speed)
        omega = m["reel_speed"]
        lo, hi = drive_moment_limits(omega, brake_moment(omega, self.M_brake, lay.slip_speed),
                                     r.radius, lay.limits.power, lay.limits.force)
        # the PI acts on -omega so that a reel running fast gets more braking moment
        u, integral, v = pi_step_expr(state[0], -omega_ref, -omega, lo, hi, self.kp, self.ki,
                                      self.dt, bias=self.hold + feedforward)
        return u, integral, ca.vertcat(omega_ref, feedforward, ca.fabs(v - u) > 1.0)
