"""Reel drive of a reel-lay vessel coupled to the lumped-mass pipeline (book section 10.4).

Groundwork model of the passive reel drive (constant brake moment) under the vessel's
swaying, to be used later for an active (wave-compensating) drive ``M_drive``.

Modelling choices (stated explicitly):

* **Reel**: a rigid drum with constant winding radius ``r_R`` (8 m) and constant inertia
  ``J`` (3e7 kg m^2; the pipe wound on the drum is included in ``J``, its decrease with
  pay-out is neglected). States: the reel angle ``theta`` relative to the vessel and its
  speed ``omega = theta'``, both positive in the pay-out sense.
* **Torque balance** (about the reel axis, which is parallel to the vessel's rotation
  axis, and the positive pay-out sense is taken as the positive sense of ``psi``)::

      J omega' = r_R T_top - M_brake - M_drive - J psi''

  ``J (omega + psi')'`` is the absolute angular momentum rate; ``- J psi''`` is the
  inertial torque of the rotating vessel frame (:func:`inertial_torque`). The translation of
  the reel centre gives no moment about the axis of a balanced drum. The brake acts against
  pay-out as a constant moment ``M_brake`` (``omega > 0`` throughout, so no Coulomb sign
  switching is modelled); ``M_drive`` is the (later: controlled) drive moment, 0 = passive.
* **Pipe tension on the reel**: the reel-to-tip span (over the ramp) is taken
  *inextensible and massless* and frictionless on the ramp, so the reel feels the axial
  tension ``T_top`` of the pipeline's top segment (``Pipeline.tension_fn(...)[-1]``,
  including its Kelvin-Voigt damping).
* **Pay-out feeds the pipeline top**: the vessel advances at the lay speed ``v_lay``
  (2000 m/h), and the pipeline model is written in the frame moving with the vessel's mean
  advance (convective / transport effects of the pipe moving axially through the catenary
  are neglected). The excess pay-out ``delta = int (r_R omega - v_lay) dt`` (a state) moves
  the pipeline's top node from the ramp tip *out along the pipe* by ``delta``, along the
  fixed direction ``-t0`` (``t0`` = static top-segment tangent, anchor -> tip; not rotated
  with ``psi``). This is the "pay-out adds to the top segment's unstretched length" choice,
  to first order: more pay-out than lay speed -> slacker pipe -> lower tension.
  Top node position ``tip(psi) - delta t0``, velocity ``tip'(psi, psi') - (r_R omega - v_lay) t0``.
* **Vessel motion**: rolling/swaying angle ``psi(t) = A sin(2 pi t / T)`` (A = 4 deg,
  T = 8 s, ``A = 0`` = calm), positive counter-clockwise in the pipeline's (x, z) plane
  (x towards the vessel's bow, z up). The ramp tip is ``30 m`` aft (``-x``) and ``15 m``
  above the rotation centre; the rotation centre is placed so that the tip is at the
  pipeline's static top for ``psi = 0`` (:func:`tip_kinematics`). The mean forward speed
  is not in the tip kinematics (it is the frame of the pipeline, see above). The default
  tip is at ``z = -3 m`` so that it stays submerged (the pipeline model assumes it).
* **Steady state without waves** (passive): ``M_brake = r_R T0`` with ``T0`` the static
  top-segment tension gives ``omega0 = v_lay / r_R``, ``delta = 0`` and the static pipeline
  as an exact equilibrium (:func:`passive_steady_state`). Note the passive reel+pipe is a
  neutral system in ``delta`` (only the pipe's damping damps it).
* **Power**: ``P = T v_lay`` (1300 kN x 2000 m/h = 722 kW; :func:`lay_power`).

Observed (8 segments, default tip at z = -3 m, T0 = 1.269 MN, t = 40..80 s): with A = 4 deg,
T = 8 s the passive reel gives tension 0.95..1.54 MN and reel speed -0.094..0.234 rad/s
(nominal 0.069), i.e. the reel briefly turns backwards -- outside the validity of the
constant-moment brake (a real brake would lock/switch sign); with A = 1 deg: 1.16..1.37 MN,
0.027..0.110 rad/s. The tip moves ~2 m along the pipe, which the reel must follow.
"""
from dataclasses import dataclass

import casadi as ca
import numpy as np

from .model import Model
from .pipeline import Pipeline, nominal_config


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
    tip_aft: float = 30.0               # tip aft of the rotation centre [m]
    tip_above: float = 15.0             # tip above the rotation centre [m]


def vessel_motion(t, amplitude_deg=4.0, period=8.0):
    """(psi, psi', psi'') of ``psi = A sin(2 pi t / T)``; works on floats and CasADi."""
    A = np.radians(amplitude_deg)
    w = 2.0 * np.pi / period
    sin = ca.sin if isinstance(t, (ca.SX, ca.MX)) else np.sin
    cos = ca.cos if isinstance(t, (ca.SX, ca.MX)) else np.cos
    return A * sin(w * t), A * w * cos(w * t), -A * w ** 2 * sin(w * t)


def inertial_torque(psi_ddot, inertia=3.0e7):
    """Inertial torque on the reel from the vessel's rotation: ``-J psi''`` [N m]."""
    return -inertia * psi_ddot


def tip_kinematics(psi, psi_dot, centre, aft=30.0, above=15.0):
    """Ramp-tip (x, z, vx, vz) for the vessel rotated by ``psi`` about ``centre``.

    Tip offset in the vessel frame ``r0 = (-aft, above)``; position ``c + R(psi) r0``,
    velocity ``psi' dR/dpsi r0``. Works on floats and CasADi symbols.
    """
    mod = ca if isinstance(psi, (ca.SX, ca.MX)) else np
    c, s = mod.cos(psi), mod.sin(psi)
    rx, rz = -aft, above
    x = centre[0] + c * rx - s * rz
    z = centre[1] + s * rx + c * rz
    vx = psi_dot * (-s * rx - c * rz)
    vz = psi_dot * (c * rx - s * rz)
    return x, z, vx, vz


class ReelLay:
    """Reel (rigid drum) + pipeline (lumped mass) + vessel swaying; see module docstring."""

    def __init__(self, reel=None, pipeline=None, n_segments=8, top_tension=1.3e6,
                 top_z=-3.0):
        self.reel = reel or ReelProperties()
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

    # ------------------------------------------------------------------ steady state
    def passive_steady_state(self):
        """No-wave passive steady state: brake ``r_R T0``, ``omega0 = v_lay / r_R``."""
        r = self.reel
        omega0 = r.lay_speed / r.radius
        return dict(omega=omega0, lay_speed=r.radius * omega0,
                    lay_speed_m_per_h=3600.0 * r.radius * omega0,
                    M_brake=r.radius * self.T0, top_tension=self.T0,
                    power=self.T0 * r.radius * omega0,
                    x0=np.r_[self.static["q"], np.zeros_like(self.static["q"]), 0.0, omega0, 0.0])

    # ------------------------------------------------------------------ symbolic
    def _build(self):
        r, P = self.reel, self.pipe
        n2 = 2 * P.nfree
        t = ca.SX.sym("t")
        x = ca.SX.sym("x", n2 * 2 + 3)
        q, v = x[:n2], x[n2:2 * n2]
        omega, delta = x[2 * n2 + 1], x[2 * n2 + 2]
        M_drive = ca.SX.sym("M_drive")
        M_brake = ca.SX.sym("M_brake")
        A = ca.SX.sym("A_deg")
        psi, dpsi, ddpsi = vessel_motion(t, 1.0, r.period)
        psi, dpsi, ddpsi = A * psi, A * dpsi, A * ddpsi
        tx, tz, tvx, tvz = tip_kinematics(psi, dpsi, self.centre, r.tip_aft, r.tip_above)
        excess = r.radius * omega - r.lay_speed
        t0 = self.t0
        top = ca.vertcat(tx - delta * t0[0], tz - delta * t0[1],
                         tvx - excess * t0[0], tvz - excess * t0[1])
        T_top = P.tension_fn(q, v, top)[-1]
        domega = (r.radius * T_top - M_brake - M_drive + inertial_torque(ddpsi, r.inertia)) / r.inertia
        xdot = ca.vertcat(P.xdot_fn(q, v, top), omega, domega, excess)
        self._t, self._x, self._u, self._p = t, x, M_drive, ca.vertcat(M_brake, A)
        self._xdot = xdot
        self._outputs = {"top_tension": T_top, "reel_speed": omega,
                         "payout_speed": r.radius * omega, "psi": psi,
                         "inertial_torque": inertial_torque(ddpsi, r.inertia),
                         "brake_power": M_brake * omega, "tip_x": top[0], "tip_z": top[1]}
        self.out_fn = ca.Function("out", [t, x, M_drive, self._p],
                                  [ca.vertcat(*self._outputs.values())])

    def casadi_model(self):
        """:class:`Model`: states [q, v, theta, omega, delta], control ``M_drive``,
        parameters ``M_brake`` (default ``r_R T0``) and ``A_deg`` (default from reel)."""
        names = [f"{c}{i}" for i in range(1, self.pipe.nfree + 1) for c in ("x", "z")]
        states = names + ["v" + s for s in names] + ["theta", "omega", "delta"]
        ss = self.passive_steady_state()
        return Model("reel_lay", self._t, self._x, self._u, self._p, self._xdot, states,
                     ["M_drive"], ["M_brake", "A_deg"],
                     [ss["M_brake"], self.reel.amplitude_deg], outputs=self._outputs,
                     x0=ss["x0"])

    # ------------------------------------------------------------------ simulation
    def simulate(self, t_end, dt=0.1, amplitude_deg=None, M_brake=None, M_drive=0.0,
                 x0=None, rtol=1e-7, atol=1e-7):
        """Passive (constant ``M_drive``) run with CVODES from the no-wave steady state.

        Returns dict(t, x, top_tension, reel_speed, psi, ...) sampled every ``dt``.
        """
        ss = self.passive_steady_state()
        A = self.reel.amplitude_deg if amplitude_deg is None else amplitude_deg
        Mb = ss["M_brake"] if M_brake is None else M_brake
        x0 = ss["x0"] if x0 is None else np.asarray(x0, float)
        tau = ca.SX.sym("tau")
        xs = ca.SX.sym("xs", x0.size)
        p = ca.vertcat(Mb, A)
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
            Y[k] = np.asarray(self.out_fn(ts[k], X[k], M_drive, [Mb, A])).ravel()
        out = dict(t=ts, x=X)
        out.update({name: Y[:, i] for i, name in enumerate(self._outputs)})
        return out
