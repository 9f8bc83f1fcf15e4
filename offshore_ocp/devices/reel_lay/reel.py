"""Reel drive of a reel-lay vessel coupled to the lumped-mass pipeline (book section 10.4).

Modelling choices (stated explicitly):

* **Reel**: a rigid drum with winding radius ``r_R`` (8 m) and inertia ``J`` (3e7 kg m^2,
  the wound pipe included); both are inputs because they change as pipe is laid, but they
  are constant during one run. States: the reel angle ``theta`` relative to the vessel and
  its speed ``omega = theta'`` (the document's omega_E), positive in the pay-out sense.
* **Torque balance** (about the reel axis, parallel to the vessel's rotation axis; the
  positive pay-out sense is the positive sense of ``psi``)::

      J omega' = r_R T_top - M_brake(omega) - M_drive - J psi''

  ``- J psi''`` is the inertial torque of the rotating vessel frame (:func:`inertial_torque`).
* **Brake** (the passive system's "braking force ... a constant set by the operator"):
  ``brake="constant"`` (default) is that literally, a constant moment ``M_b`` whatever the
  reel's direction, as a hydraulic back-tension motor at a set pressure gives: where the
  pipe pulls less than ``M_b / r_R`` the reel slows and briefly turns backwards (reels
  in). ``brake="friction"`` is a friction brake, whose moment opposes the reel's slip,
  ``M_b tanh(omega / omega_s)`` (regularised Coulomb, slip speed ``omega_s`` = 0.005
  rad/s): it cannot turn the reel backwards but stops and holds it, and then the tension
  follows the ramp tip. Which one the document's passive reel is, the text does not say;
  both are here and the README compares them.
* **Drive** (the active system's electric motor behind a frequency converter): a moment
  ``M_drive`` (positive = braking, like the brake) that the converter *limits by the actual
  reel speed*: the force through the drive structure ``|M_brake(omega) + M_drive| / r_R``
  at most ``F_max`` (2000 kN) and the motor power ``|M_drive omega|`` at most ``P_max``
  (670 kW) (:func:`drive_moment_limits`). This is the document's "successive reduction of
  drive force after exceeding admissible forces": past a limit the moment is cut back to
  the admissible one, and as the reel speeds up the power limit ``P_max / |omega|`` cuts it
  further. The model's control is the *commanded* moment; the applied one is an output.
  With ``limiter=False`` (for optimal control, where the limits are constraints) the
  command is applied as is.
* **Power budget readings**: 1300 kN at 2000 m/h is 722 kW (:func:`lay_power`), more than the
  670 kW drive. ``"brake+drive"`` (default): the operator's constant brake stays and holds
  the mean tension; the drive adds a compensating moment. ``"all-electric"``: no brake
  (``M_b = 0``), the drive alone must hold the pipe, which it cannot at 2000 m/h: the reel
  runs away (see :meth:`ReelLay.parameters`).
* **Pipe tension on the reel**: the reel-to-tip span (over the ramp) is taken inextensible,
  massless and frictionless, so the reel feels the axial tension ``T_top`` of the pipeline's
  top segment (with its Kelvin-Voigt damping).
* **Pay-out feeds the pipeline top**: the vessel advances at the lay speed ``v_lay``
  (2000 m/h) and the pipeline model is written in the frame moving with that mean advance.
  The excess pay-out ``delta = int (r_R omega - v_lay) dt`` (a state) moves the pipeline's
  top node from the ramp tip out along the pipe by ``delta``, along the fixed static top
  tangent ``-t0`` (``t0``: anchor -> tip). Top node ``tip(psi) - delta t0``.
* **Vessel motion**: swaying angle ``psi(t) = A r(t) sin(2 pi t / T)`` with a C2 ramp
  ``r`` (quintic smoothstep) over the first ``ramp_s`` seconds; ``psi`` is positive
  counter-clockwise in the pipeline's (x, z) plane (x towards the bow, z up). The ramp tip
  is ``tip_aft`` (30 m) aft and ``tip_above`` (15 m) above the rotation centre; the centre is
  placed so that the tip sits at the pipeline's static top for ``psi = 0``. The default tip
  is at ``z = -3 m`` so that it stays submerged (the pipeline model assumes it).
  In an irregular sea (``swaying_components = K > 0``) ``psi`` is the vessel's pitch, a sum
  of K harmonic components held in the parameter vector (:mod:`.irregular_swaying`),
  ramped in the same way and added to the harmonic term (whose ``A`` is then 0).
* **Steady state without waves** (brake+drive reading): ``M_b = r_R T0`` gives
  ``omega0 = v_lay / r_R``, ``delta = 0`` and the static pipeline as an exact equilibrium.

What the ramp-tip geometry implies (reference case): the tip moves ``dR/dpsi r0 . t0`` =
28 m per radian along the pipe, about 2 m at 4 deg; at T = 8 s that is 1.5 m/s of pay-out
swing on a 0.56 m/s lay speed, so following it exactly would need the reel to turn
backwards, which the brake forbids: full compensation is impossible there, as the
document says.
"""
from dataclasses import dataclass

import casadi as ca
import numpy as np

from ...models.model import Model
from .irregular_swaying import swaying_sum
from .pipeline import Pipeline, nominal_config

READINGS = ("brake+drive", "all-electric")
BRAKES = ("friction", "constant")


def lay_power(tension=1.3e6, lay_speed_m_per_h=2000.0):
    """Mechanical power [W] to hold back the pipe: ``T v`` (1.3 MN, 2000 m/h -> 722 kW)."""
    return tension * lay_speed_m_per_h / 3600.0


@dataclass(frozen=True)
class ReelProperties:
    radius: float = 8.0                 # winding radius r_R [m]
    inertia: float = 3.0e7              # J [kg m^2]
    lay_speed: float = 2000.0 / 3600.0  # v_lay [m/s]
    amplitude_deg: float = 4.0          # A of psi [deg] (0 = no waves)
    period: float = 8.0                 # T of psi [s]
    ramp_s: float = 0.0                 # wave ramped in over this time [s] (0 = none)
    tip_aft: float = 30.0               # tip aft of the rotation centre [m]
    tip_above: float = 15.0             # tip above the rotation centre [m]
    brake: str = "constant"             # "constant" or "friction" (see module docstring)
    brake_slip_speed: float = 0.005     # omega_s of the friction brake [rad/s]

    def __post_init__(self):
        if self.brake not in BRAKES:
            raise ValueError(f"brake {self.brake!r}: expected one of {', '.join(BRAKES)}")


@dataclass(frozen=True)
class DriveLimits:
    power: float = 670e3                # P_max of the electric drive [W]
    force: float = 2000e3               # F_max through the drive structure [N]
    reading: str = "brake+drive"        # or "all-electric" (no brake)

    def __post_init__(self):
        if self.reading not in READINGS:
            raise ValueError(f"reading {self.reading!r}: expected one of {', '.join(READINGS)}")


def _math(*values):
    return ca if any(isinstance(v, (ca.SX, ca.MX)) for v in values) else np


def wave_ramp(t, ramp_s):
    """(r, r', r'') of the quintic smoothstep ramp 0 -> 1 over <0, ramp_s> (C2)."""
    if ramp_s <= 0:
        return 1.0, 0.0, 0.0
    m = _math(t)
    s = m.fmin(m.fmax(t / ramp_s, 0.0), 1.0) if m is ca else np.clip(t / ramp_s, 0.0, 1.0)
    r = s ** 3 * (10.0 - 15.0 * s + 6.0 * s ** 2)
    dr = 30.0 * s ** 2 * (1.0 - s) ** 2 / ramp_s
    ddr = 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s) / ramp_s ** 2
    return r, dr, ddr


def ramped(t, series, ramp_s):
    """(psi, psi', psi'') of ``r(t) S(t)`` from ``series = (S, S', S'')`` (product rule)."""
    S, dS, ddS = series
    r, dr, ddr = wave_ramp(t, ramp_s)
    return r * S, dr * S + r * dS, ddr * S + 2.0 * dr * dS + r * ddS


def vessel_motion(t, amplitude_deg=4.0, period=8.0, ramp_s=0.0):
    """(psi, psi', psi'') of ``psi = A r(t) sin(2 pi t / T)``; floats, arrays or CasADi."""
    m = _math(t, amplitude_deg, period)
    A = amplitude_deg * np.pi / 180.0
    w = 2.0 * np.pi / period
    s, c = m.sin(w * t), m.cos(w * t)
    r, dr, ddr = wave_ramp(t, ramp_s)
    psi = A * r * s
    dpsi = A * (dr * s + r * w * c)
    ddpsi = A * (ddr * s + 2.0 * dr * w * c - r * w ** 2 * s)
    return psi, dpsi, ddpsi


def inertial_torque(psi_ddot, inertia=3.0e7):
    """Inertial torque on the reel from the vessel's rotation: ``-J psi''`` [N m]."""
    return -inertia * psi_ddot


def brake_moment(omega, M_brake, slip_speed=0.005):
    """Friction brake opposing the reel's slip, ``M_b tanh(omega / omega_s)``; with
    ``slip_speed = 0`` a constant moment ``M_b`` whatever the reel's direction."""
    if slip_speed == 0:
        return M_brake + 0.0 * omega
    return M_brake * _math(omega, M_brake).tanh(omega / slip_speed)


def drive_moment_limits(omega, brake, radius, power, force, speed_floor=1e-3):
    """Admissible drive moments (lo, hi): ``|brake + M| <= r_R F_max`` and
    ``|M omega| <= P_max`` (``|omega|`` smoothed by ``speed_floor``)."""
    m = _math(omega, brake)
    speed = m.sqrt(omega ** 2 + speed_floor ** 2)
    by_power = power / speed
    hi = m.fmin(radius * force - brake, by_power) if m is ca else np.minimum(radius * force - brake, by_power)
    lo = m.fmax(-radius * force - brake, -by_power) if m is ca else np.maximum(-radius * force - brake, -by_power)
    return lo, hi


def tip_kinematics(psi, psi_dot, centre, aft=30.0, above=15.0, psi_ddot=None):
    """Ramp-tip (x, z, vx, vz[, ax, az]) for the vessel rotated by ``psi`` about ``centre``.

    Tip offset in the vessel frame ``r0 = (-aft, above)``; position ``c + R(psi) r0``,
    velocity ``psi' R' r0``, acceleration ``psi'' R' r0 - psi'^2 R r0``.
    """
    m = _math(psi, psi_dot)
    c, s = m.cos(psi), m.sin(psi)
    rx, rz = -aft, above
    x = centre[0] + c * rx - s * rz
    z = centre[1] + s * rx + c * rz
    dx, dz = -s * rx - c * rz, c * rx - s * rz            # R' r0
    out = (x, z, psi_dot * dx, psi_dot * dz)
    if psi_ddot is None:
        return out
    return out + (psi_ddot * dx - psi_dot ** 2 * (c * rx - s * rz),
                  psi_ddot * dz - psi_dot ** 2 * (s * rx + c * rz))


class ReelLay:
    """Reel (rigid drum) + pipeline (lumped mass) + vessel swaying; see module docstring.
    ``swaying_components`` K > 0 adds K harmonic components of the swaying (an irregular
    sea's pitch) to the parameter vector; K = 0 is the harmonic swaying alone."""

    def __init__(self, reel=None, pipeline=None, n_segments=8, top_tension=1.3e6,
                 top_z=-3.0, limits=None, swaying_components=0):
        self.reel = reel or ReelProperties()
        self.swaying_components = int(swaying_components)
        if self.swaying_components < 0:
            raise ValueError(f"swaying_components must be >= 0, not {swaying_components}")
        self.limits = limits or DriveLimits()
        if pipeline is None:
            cfg, _ = nominal_config(n_segments, top_tension=top_tension, top_z=top_z)
            pipeline = Pipeline(cfg)
        self.pipe = pipeline
        self.static = pipeline.solve_static()
        top = np.asarray(pipeline.cfg.top, float)
        self.tip0 = top
        self.centre = top - np.array([-self.reel.tip_aft, self.reel.tip_above])
        nodes = self.static["nodes"]
        d = nodes[-1] - nodes[-2]
        self.t0 = d / np.linalg.norm(d)            # static top tangent, anchor -> tip
        self.T0 = float(self.static["top_segment_tension"])
        self._build()

    @property
    def slip_speed(self):
        """The brake's slip speed; 0 for a constant braking moment."""
        return self.reel.brake_slip_speed if self.reel.brake == "friction" else 0.0

    @property
    def omega0(self):
        """Nominal reel speed ``v_lay / r_R`` [rad/s]."""
        return self.reel.lay_speed / self.reel.radius

    def tip_along(self, psi, dpsi, ddpsi, aft=None, above=None):
        """Ramp tip's displacement, speed and acceleration along the pipe (along ``t0``)
        for lever ``aft`` x ``above`` (default the true ones): what the reel must pay out."""
        r = self.reel
        aft = r.tip_aft if aft is None else aft
        above = r.tip_above if above is None else above
        centre = self.tip0 - np.array([-aft, above])
        x, z, vx, vz, ax, az = tip_kinematics(psi, dpsi, centre, aft, above, ddpsi)
        t0 = self.t0
        return ((x - self.tip0[0]) * t0[0] + (z - self.tip0[1]) * t0[1],
                vx * t0[0] + vz * t0[1], ax * t0[0] + az * t0[1])

    # ------------------------------------------------------------------ steady state
    def passive_steady_state(self):
        """No-wave steady state of the brake+drive reading: brake ``r_R T0``,
        ``omega0 = v_lay / r_R`` (the brake's creep at omega0 is included)."""
        r = self.reel
        omega0 = self.omega0
        M_brake = r.radius * self.T0 / (np.tanh(omega0 / self.slip_speed) if self.slip_speed else 1.0)
        return dict(omega=omega0, lay_speed=r.radius * omega0,
                    lay_speed_m_per_h=3600.0 * r.radius * omega0,
                    M_brake=M_brake, top_tension=self.T0,
                    power=self.T0 * r.radius * omega0,
                    x0=np.r_[self.static["q"], np.zeros_like(self.static["q"]), 0.0, omega0, 0.0])

    def parameters(self, amplitude_deg=None, period=None, limits=None, M_brake=None, swaying=None):
        """Parameter vector [M_brake, A_deg, period_s, P_max, F_max] of :meth:`casadi_model`
        for a reading: "brake+drive" keeps the operator's brake at ``r_R T0``,
        "all-electric" sets it to zero. With K swaying components it goes on with
        ``swaying`` (:class:`~.irregular_swaying.SwayingComponents`; None: none) padded to K."""
        r, lim = self.reel, limits or self.limits
        if M_brake is None:
            M_brake = self.passive_steady_state()["M_brake"] if lim.reading == "brake+drive" else 0.0
        p = np.array([M_brake,
                      r.amplitude_deg if amplitude_deg is None else amplitude_deg,
                      r.period if period is None else period, lim.power, lim.force], float)
        k = self.swaying_components
        if swaying is not None and not k:
            raise ValueError("this ReelLay has no swaying components (swaying_components = 0)")
        if not k:
            return p
        return np.r_[p, np.zeros(3 * k) if swaying is None else swaying.parameters(k)]

    def swaying_parameter_names(self):
        """Names of the swaying components' parameters (after the five of the harmonic model)."""
        k = range(1, self.swaying_components + 1)
        return ([f"swaying_amplitude_{i}" for i in k] + [f"swaying_omega_{i}" for i in k]
                + [f"swaying_phase_{i}" for i in k])

    # ------------------------------------------------------------------ symbolic
    def _build(self):
        r, P = self.reel, self.pipe
        n2 = 2 * P.nfree
        t = ca.SX.sym("t")
        x = ca.SX.sym("x", n2 * 2 + 3)
        q, v = x[:n2], x[n2:2 * n2]
        omega, delta = x[2 * n2 + 1], x[2 * n2 + 2]
        M_cmd = ca.SX.sym("M_drive")
        k = self.swaying_components
        p = ca.SX.sym("p", 5 + 3 * k)
        M_b, A, period, P_max, F_max = (p[i] for i in range(5))
        psi, dpsi, ddpsi = vessel_motion(t, A, period, r.ramp_s)
        if k:
            sea = ramped(t, swaying_sum(t, p[5:5 + k], p[5 + k:5 + 2 * k], p[5 + 2 * k:]), r.ramp_s)
            psi, dpsi, ddpsi = psi + sea[0], dpsi + sea[1], ddpsi + sea[2]
        tx, tz, tvx, tvz = tip_kinematics(psi, dpsi, self.centre, r.tip_aft, r.tip_above)
        excess = r.radius * omega - r.lay_speed
        t0 = self.t0
        top = ca.vertcat(tx - delta * t0[0], tz - delta * t0[1],
                         tvx - excess * t0[0], tvz - excess * t0[1])
        T_top = P.tension_fn(q, v, top)[-1]
        brake = brake_moment(omega, M_b, self.slip_speed)
        lo, hi = drive_moment_limits(omega, brake, r.radius, P_max, F_max)
        self._t, self._x, self._u, self._p = t, x, M_cmd, p
        along = (tx - self.tip0[0]) * t0[0] + (tz - self.tip0[1]) * t0[1]
        self._pieces = {}
        for limiter in (True, False):
            M_drive = ca.fmin(ca.fmax(M_cmd, lo), hi) if limiter else M_cmd
            domega = (r.radius * T_top - brake - M_drive + inertial_torque(ddpsi, r.inertia)) / r.inertia
            xdot = ca.vertcat(P.xdot_fn(q, v, top), omega, domega, excess)
            outputs = {"top_tension": T_top, "reel_speed": omega,
                       "payout_speed": r.radius * omega, "psi": psi, "psi_dot": dpsi,
                       "psi_ddot": ddpsi, "inertial_torque": inertial_torque(ddpsi, r.inertia),
                       "brake_moment": brake, "drive_moment": M_drive,
                       "drive_power": M_drive * omega,
                       "structure_force": (brake + M_drive) / r.radius,
                       "drive_moment_min": lo, "drive_moment_max": hi,
                       "tip_along": along, "top_along": along - delta, "excess_payout": delta,
                       "tip_x": top[0], "tip_z": top[1]}
            self._pieces[limiter] = (xdot, outputs)
        self._xdot, self._outputs = self._pieces[True]
        self.out_fn = ca.Function("out", [t, x, M_cmd, p], [ca.vertcat(*self._outputs.values())])

    def casadi_model(self, limiter=True, moment_unit=1.0):
        """:class:`Model`: states [q, v, theta, omega, delta], control ``M_drive`` (the
        commanded drive moment; applied through the converter's limits if ``limiter``),
        parameters M_brake, A_deg, period_s, power_max, force_max (and the swaying
        components', :meth:`swaying_parameter_names`). ``moment_unit`` (e.g.
        1e6) makes the control the moment in that unit (``M_drive_MNm``), which an
        optimiser needs: in N m its steps are a million times the states'."""
        names = [f"{c}{i}" for i in range(1, self.pipe.nfree + 1) for c in ("x", "z")]
        states = names + ["v" + s for s in names] + ["theta", "omega", "delta"]
        xdot, outputs = self._pieces[bool(limiter)]
        u, control = self._u, "M_drive"
        if moment_unit != 1.0:
            u = ca.SX.sym("M_drive_scaled")
            control = "M_drive_MNm" if moment_unit == 1e6 else f"M_drive_per_{moment_unit:g}Nm"
            xdot = ca.substitute(xdot, self._u, moment_unit * u)
            outputs = {k: ca.substitute(v, self._u, moment_unit * u) for k, v in outputs.items()}
        return Model("reel_lay", self._t, self._x, u, self._p, xdot, states,
                     [control], ["M_brake", "A_deg", "period_s", "power_max", "force_max"]
                     + self.swaying_parameter_names(),
                     self.parameters(), outputs=outputs, x0=self.passive_steady_state()["x0"])

    # ------------------------------------------------------------------ simulation
    def simulate(self, t_end, dt=0.1, amplitude_deg=None, M_brake=None, M_drive=0.0,
                 x0=None, period=None, rtol=1e-7, atol=1e-7):
        """Constant commanded ``M_drive`` run with CVODES from the no-wave steady state
        (a reference for the sampled closed loop). Returns dict(t, x, outputs...)."""
        ss = self.passive_steady_state()
        x0 = ss["x0"] if x0 is None else np.asarray(x0, float)
        p = self.parameters(amplitude_deg, period, M_brake=M_brake)
        tau = ca.SX.sym("tau")
        xs = ca.SX.sym("xs", x0.size)
        ode = ca.substitute(self._xdot, ca.vertcat(self._t, self._x, self._u, self._p),
                            ca.vertcat(tau, xs, M_drive, p))
        F = ca.integrator("F", "cvodes", {"x": ca.vertcat(xs, tau), "ode": ca.vertcat(ode, 1.0)},
                          0.0, dt, {"abstol": atol, "reltol": rtol})
        ts = np.arange(0.0, t_end + 0.5 * dt, dt)
        X = np.empty((ts.size, x0.size))
        Y = np.empty((ts.size, len(self._outputs)))
        xa = np.r_[x0, 0.0]
        for k in range(ts.size):
            if k:
                xa = np.asarray(F(x0=xa)["xf"]).ravel()
            X[k] = xa[:-1]
            Y[k] = np.asarray(self.out_fn(ts[k], X[k], M_drive, p)).ravel()
        out = dict(t=ts, x=X)
        out.update({name: Y[:, i] for i, name in enumerate(self._outputs)})
        return out
