"""Basic (higher-fidelity) model of the offshore jib crane with the auxiliary system,
section 10.3.2, Table 10.1 (right column), eqs. (10.44)-(10.48). Numeric (numpy/scipy);
CasADi only derives and evaluates the Lagrangian.

Generalised coordinates (10.44), 14 + m of them:

    q = [q_A (6) | phi, psi | q_J (m) | alpha, gamma, theta | x_L, y_L, z_L]

- q_A = [x, y, z, roll, pitch, yaw] of the deck (the T_D of (10.41)), kinematically forced:
  q_A = alpha_A(t) (10.45)/(10.48). They are kept in the Lagrangian, so the mass matrix A
  and the right side F of (10.47) have their rows, but they are eliminated from the
  integration: the 8 + m other accelerations follow from their rows with q_A'' = alpha_A'',
  and the reactions R^(A) of (10.46) are computed afterwards from the base rows,
  R_gen = (A q'' - F)_A (that is (10.47) with D = [I_6; 0]). R_gen's last three entries are
  conjugate to the Euler angles; they are turned into the moment M about the deck origin
  by R_gen = G^T M, omega = G [roll', pitch', yaw'] (G of R = Rz(yaw) Ry(pitch) Rx(roll)).
  ``reactions`` are [F_x, F_y, F_z, M_x, M_y, M_z] in inertial axes, moment about the deck
  origin; the force and moment the deck exerts on the crane (at rest: F_z = total weight).
- phi (slewing, about the deck z axis through the jib foot) and psi (luffing, about the
  jib foot's horizontal axis): the upper structure and the jib's rigid motion.
- q_J: the jib, a uniform Euler-Bernoulli box beam of length d clamped in the luffing
  frame at its foot (``pedestal`` in deck axes), flexible in both bending planes by the
  modal method: m/2 cantilever modes deflect it in the luffing plane (along e3, normal to
  the jib in its vertical plane), m/2 in the slewing plane (along e2, horizontal). Each
  mode is scaled to a unit tip deflection (``modal_beam.py``). Floating frame of reference,
  small elastic deflection: no foreshortening, so no geometric stiffening by the axial
  load (the jib's compression is ~1.5 % of its Euler load); the section's rotary inertia
  and the jib's torsion are neglected; modal damping 2 zeta sqrt(k_i m_i) on each mode.
  m = 4 by default: one mode per plane gets the static tip deflection under the hanging
  load and the jib's weight 2.4 % short of beam theory, two get it within 0.5 %; the second modes (139 rad/s)
  are already far above every excitation (waves <= 1.56 rad/s, rope-load bounce ~10 rad/s).
- alpha: the hoisting winch drum, a rotary inertia J_B (its spin is not coupled to the
  deck's rotation: the drum's gyroscopic terms are neglected); rope paid in for alpha > 0.
- gamma, theta: the auxiliary element, a rigid slender rod of mass m_E and length L_D
  hinged at the deflected jib tip G; its direction in the hinge frame {G} is r'_D / L_D of
  (10.50) (z' down). {G} is fixed to the jib tip: it turns with the jib (phi, psi) and with
  the tip's elastic slope (a Cayley rotation, exact orthogonal), and is mounted so that it
  is the simplified model's T_G frame (10.52) in the loaded static state (z' vertical at
  rest: the element hangs plumb, the load under D, as in the simplified model).
- x_L, y_L, z_L: the load, a point mass, inertial; horizontal linear drag as in the
  simplified model. An optional pedestal mass is rigid on the deck (reactions only).

Drives (Table 10.1): each drive coordinate q_j in (phi, psi, alpha, gamma, theta) is
driven kinematically through a parallel spring and damper toward its commanded function
c_j(t): Q_j = P_j + k_j (c_j - q_j) + b_j (c_j' - q_j'), with P_j the static drive
force/torque at t = 0 (the drive holds the static load, so a drive error is zero at rest;
in the stiff limit P_j does not matter). phi and psi are commanded constant (the slewing
and luffing angles of the simplified model); alpha, theta, gamma follow the drive
functions computed on the simplified model.

Rope (flexible with damping, tension only), as in the simplified model: from G along the
element to D, then to the load, stretch L_D + L_DL - L_0 + alpha r_B, stiffness
c_l = EA/(L_0 - alpha r_B), damping b_l = 2 zeta sqrt(c_l(0) m_L), S = max(0, c_l stretch
+ b_l stretch'); the part of the rope from the drum to G along the jib is of constant
length (its tension is internal to the crane). L_0 is set so the load hangs at the
simplified model's depth in the static state.

Equations of motion: Lagrange's equations of the second kind derived by algorithmic
differentiation of T, V (CasADi SX): the residual
E(q, q', q'') = d/dt dT/dq' - dT/dq + dV/dq - Q_nc, whose non-base rows vanish and whose
base rows are R_gen.

Integration: the average-acceleration Newmark rule (the trapezoidal rule on q, q':
implicit, A-stable, second order, no numerical dissipation, so the energy test is
meaningful and the jib's and drives' stiff modes do not limit the step), solved each step
by a simplified Newton iteration on q''_{n+1} with the exact Jacobian of the step residual
refreshed every few steps (and whenever the iteration slows). Default step 2.5 ms: halving
it changes the load's path by < 1 um and eta by < 3e-5 on the optimised drives (the
benchmark measures it); the second jib modes (139 rad/s, omega h = 0.35) are resolved, the
stiff drive modes (~700 rad/s, near-critically damped) are not and need not be.

Use::

    crane = FlexibleJibCrane(JibCraneParameters(...), FlexibleJibParameters.from_dict(block), motion)
    out = crane.simulate(drives_from_result(result), horizon=20.0)   # or drives_from_table(csv)
    out["t"], out["load_x"], out["rope_tension"], out["eta"], out["error_theta"],
    out["tip_deflection_dynamic"], out["reactions"]   # (k, 6): F_x, F_y, F_z, M_x, M_y, M_z
    report, controlled, idle = verify(params, full_params, motion, trajectories)  # ocp verify
"""
import time as _time
from types import SimpleNamespace

import casadi as ca
import numpy as np
import scipy.linalg as sla

from ...motion import VesselMotion, deck_rotation
from ...rfem.modal_beam import CantileverModes
from ...rfem.newmark import newmark_predictor, newmark_update
from .full_model_parameters import DRIVE_NAMES, FlexibleJibParameters
from .model import JibCraneParameters, element_end

COMMANDED = ("drum", "theta", "gamma")                             # order of drives(t)
BASE_NAMES = ("x", "y", "z", "roll", "pitch", "yaw")
REACTION_NAMES = ("F_x", "F_y", "F_z", "M_x", "M_y", "M_z")


# ---- small symbolic helpers ---------------------------------------------------------------
def _skew(v):
    return ca.vertcat(ca.horzcat(0, -v[2], v[1]), ca.horzcat(v[2], 0, -v[0]), ca.horzcat(-v[1], v[0], 0))


def _cayley(rho):
    """Exact rotation for a small rotation vector rho (angle 2 atan(|rho|/2) ~ |rho|)."""
    S = _skew(rho)
    return ca.SX.eye(3) + 4.0 / (4.0 + ca.dot(rho, rho)) * (S + ca.mtimes(S, S) / 2.0)


def _rz(a):
    c, s = ca.cos(a), ca.sin(a)
    return ca.vertcat(ca.horzcat(c, -s, 0), ca.horzcat(s, c, 0), ca.horzcat(0, 0, 1))


def _ry(a):
    c, s = ca.cos(a), ca.sin(a)
    return ca.vertcat(ca.horzcat(c, 0, s), ca.horzcat(0, 1, 0), ca.horzcat(-s, 0, c))


def _np_rot(phi, psi):
    c, s, cp, sp = np.cos(phi), np.sin(phi), np.cos(psi), np.sin(psi)
    rz = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])
    ry = np.array([[cp, 0, -sp], [0, 1.0, 0], [sp, 0, cp]])        # Ry(-psi)
    return rz @ ry


class _Buffered:
    """A CasADi function of one dense vector evaluated through preallocated numpy buffers."""

    def __init__(self, f):
        self.f = f
        self.arg = np.zeros(f.size1_in(0))
        self.res = np.zeros(f.size1_out(0) * f.size2_out(0))
        self.bind()

    def bind(self):
        self._buf, self._trigger = self.f.buffer()
        self._buf.set_arg(0, memoryview(self.arg))
        self._buf.set_res(0, memoryview(self.res))

    def __call__(self):
        self._trigger()
        return self.res.copy()


class FlexibleJibCrane:
    """The basic model: ``FlexibleJibCrane(params, full_params, motion).simulate(drives, ...)``."""

    def __init__(self, params: JibCraneParameters, full_params: FlexibleJibParameters = None, motion=None):
        self.params = params
        self.full = full_params or FlexibleJibParameters()
        self.motion = motion if motion is not None else VesselMotion()
        fp = self.full
        self.m = fp.modes
        self.half = fp.modes // 2
        self.cantilever = CantileverModes.compute(self.half, params.jib_length)
        sec, mat = fp.section, fp.material
        self.mass_per_length = mat.density * sec.A
        self.jib_mass = self.mass_per_length * params.jib_length
        self.EI_luffing_plane = mat.E * sec.I_y       # deflection along e3 bends about e2
        self.EI_slewing_plane = mat.E * sec.I_z       # deflection along e2 bends about e3
        self.element_inertia = (fp.element_inertia if fp.element_inertia is not None
                                else fp.element_mass * params.element_length**2 / 12.0)
        self.pedestal_com = (np.array(fp.pedestal_com, float) if fp.pedestal_com is not None
                             else np.array([params.pedestal[0], params.pedestal[1], params.pedestal[2] / 2]))
        m = self.m
        self.n = 8 + m
        self.i_phi, self.i_psi = 0, 1
        self.i_modes = slice(2, 2 + m)
        self.i_alpha, self.i_gamma, self.i_theta = 2 + m, 3 + m, 4 + m
        self.i_load = slice(5 + m, 8 + m)
        self.drive_index = np.array([self.i_phi, self.i_psi, self.i_alpha, self.i_gamma, self.i_theta])
        # q_J1 .. q_J(m/2): luffing-plane modes (tip deflection along e3), then the slewing plane (e2)
        self.coordinate_names = (("phi", "psi") + tuple(f"q_J{i + 1}" for i in range(m))
                                 + ("alpha", "gamma", "theta", "x_L", "y_L", "z_L"))
        self._build()
        self._static()

    # ---- the Lagrangian ----------------------------------------------------------------
    def _build(self):
        """T, V and the non-potential forces of the bodies, Lagrange's equations by AD, and
        the CasADi functions the statics, the Newmark step and the outputs evaluate."""
        s = self._symbols()
        self._jib_kinematics(s)
        self._element_kinematics(s)
        self._load_and_pedestal_kinematics(s)
        T_jib, V_jib = self._jib_energies(s)
        T_el, V_el = self._element_energies(s)
        T_load, V_load = self._load_energies(s)
        T_ped, V_ped = self._pedestal_energies(s)
        V_elastic, c_modal = self._jib_modal_stiffness(s)
        T = T_jib + T_el + T_load + self._drum_energy(s) + T_ped
        V = V_jib + V_el + V_load + V_ped + V_elastic
        Qnc = ca.SX.zeros(6 + self.n)                  # non-potential forces
        self._drive_springs(s, Qnc)
        Qnc -= self._rope(s)
        self._drag_and_jib_damping(s, Qnc, c_modal)
        s.En, s.EA_ = self._lagrange_equations(s, T, V, Qnc)
        self._newmark_functions(s)
        self._output_functions(s, self._energy_terms(s, T, V), self._momenta(s))
        self._base_of_t = self._deck_motion_function()

    def _symbols(self):
        """Base pose, rate, acceleration q_A, q_A', q_A'' (6 each); q, q', q'' of the 8 + m
        other coordinates; drive commands and rates; the parameters L0, hinge mounting
        rotation (2), drive preloads (5), rope damping; d(X), the time derivative of X."""
        n, m = self.n, self.m
        s = SimpleNamespace()
        s.QA, s.VA, s.AA = (ca.SX.sym(nm, 6) for nm in ("qA", "vA", "aA"))
        s.q, s.v, s.a = (ca.SX.sym(nm, n) for nm in ("q", "v", "a"))
        s.cmd, s.cmd_rate = ca.SX.sym("c", 5), ca.SX.sym("cd", 5)
        s.L0, s.mount, s.preload, s.b_rope = ca.SX.sym("L0"), ca.SX.sym("mount", 2), ca.SX.sym("P", 5), ca.SX.sym("b")
        s.par = ca.vertcat(s.L0, s.mount, s.preload, s.b_rope)
        s.Q, s.Qd, s.Qdd = ca.vertcat(s.QA, s.q), ca.vertcat(s.VA, s.v), ca.vertcat(s.AA, s.a)
        s.base, s.drv = ca.vertcat(s.QA, s.VA, s.AA), ca.vertcat(s.cmd, s.cmd_rate)
        s.qJ, s.alpha, s.gamma, s.theta = s.q[2:2 + m], s.q[self.i_alpha], s.q[self.i_gamma], s.q[self.i_theta]
        s.rL = s.q[5 + m:8 + m]
        s.d = lambda X: ca.jtimes(X, s.Q, s.Qd)
        return s

    def _jib_kinematics(self, s):
        """Deck frame, the jib's frame R_B (slewing phi, luffing psi), its foot A0 and axis A1,
        the modal deflections B_i (luffing-plane modes first) and their modal integrals, the
        tip G and the small rotation rho of the tip's elastic slope."""
        P, md, m, h = self.params, self.cantilever, self.m, self.half
        s.R_D = deck_rotation(s.QA[3], s.QA[4], s.QA[5])
        s.p_D = s.QA[0:3]
        s.R_B = ca.mtimes(s.R_D, ca.mtimes(_rz(s.q[0]), _ry(-s.q[1])))
        s.e1, s.e2, s.e3 = ca.DM([1, 0, 0]), ca.DM([0, 1, 0]), ca.DM([0, 0, 1])
        dirs = [s.e3] * h + [s.e2] * h
        s.k_of = list(range(h)) * 2                     # mode number within its plane
        s.I1 = np.array([md.int_phi[k] for k in s.k_of])
        s.I2 = np.array([md.int_s_phi[k] for k in s.k_of])
        s.I3 = np.array([[md.int_phi_phi[k, l] for l in s.k_of] for k in s.k_of])
        s.A0 = s.p_D + ca.mtimes(s.R_D, ca.DM(P.pedestal))              # jib foot
        s.A1 = ca.mtimes(s.R_B, s.e1)
        s.B = [s.qJ[i] * ca.mtimes(s.R_B, dirs[i]) for i in range(m)]
        s.A0d, s.A1d = s.d(s.A0), s.d(s.A1)
        s.Bd = [s.d(b) for b in s.B]
        s.deflection = sum((s.qJ[i] * dirs[i] for i in range(m)), ca.SX.zeros(3))      # at the tip (phi = 1)
        s.r_G = s.A0 + ca.mtimes(s.R_B, P.jib_length * s.e1 + s.deflection)
        slope = md.tip_slope
        s.rho = ca.vertcat(0, -sum(slope[s.k_of[i]] * s.qJ[i] for i in range(h)),
                           sum(slope[s.k_of[i]] * s.qJ[i] for i in range(h, m)))

    def _jib_energies(self, s):
        """T and V of the uniform jib from the modal integrals of its deflection shapes."""
        L, mu, g = self.params.jib_length, self.mass_per_length, self.params.gravity
        A0d, A1d, Bd, I1, I2, I3 = s.A0d, s.A1d, s.Bd, s.I1, s.I2, s.I3
        T_jib = L * ca.dot(A0d, A0d) + L**2 * ca.dot(A0d, A1d) + L**3 / 3 * ca.dot(A1d, A1d)
        for i in range(self.m):
            T_jib += 2 * I1[i] * ca.dot(A0d, Bd[i]) + 2 * I2[i] * ca.dot(A1d, Bd[i])
            for j in range(self.m):
                if I3[i, j] != 0.0:
                    T_jib += I3[i, j] * ca.dot(Bd[i], Bd[j])
        T_jib = 0.5 * mu * T_jib
        V_jib = mu * g * (L * s.A0[2] + L**2 / 2 * s.A1[2] + sum(I1[i] * s.B[i][2] for i in range(self.m)))
        return T_jib, V_jib

    def _element_kinematics(self, s):
        """The hinge frame {G} (jib frame, tip slope, mounting), the element's unit vector u
        from G to D, its end D and centre of mass E."""
        P, fp = self.params, self.full
        rot_G, _ = P.jib_transform()
        C_G = _np_rot(P.slewing_angle, P.luffing_angle).T @ rot_G
        mount_rot = _cayley(ca.vertcat(0, s.mount[0], s.mount[1]))
        R_H = ca.mtimes(ca.mtimes(s.R_B, _cayley(s.rho)), ca.mtimes(mount_rot.T, ca.DM(C_G)))
        s.u = ca.mtimes(R_H, element_end(s.theta, s.gamma, 1.0))       # unit vector G -> D
        s.r_D = s.r_G + P.element_length * s.u
        s.r_E = s.r_G + fp.element_com * P.element_length * s.u
        s.vE, s.ud = s.d(s.r_E), s.d(s.u)

    def _load_and_pedestal_kinematics(self, s):
        """Load velocity; the pedestal's centre of mass, rigid on the deck, and its velocity."""
        s.vL = s.d(s.rL)
        s.r_P = s.p_D + ca.mtimes(s.R_D, ca.DM(self.pedestal_com))
        s.vP = s.d(s.r_P)

    def _element_energies(self, s):
        fp = self.full
        T_el = 0.5 * fp.element_mass * ca.dot(s.vE, s.vE) + 0.5 * self.element_inertia * ca.dot(s.ud, s.ud)
        return T_el, fp.element_mass * self.params.gravity * s.r_E[2]

    def _load_energies(self, s):
        P = self.params
        return 0.5 * P.load_mass * ca.dot(s.vL, s.vL), P.load_mass * P.gravity * s.rL[2]

    def _drum_energy(self, s):
        return 0.5 * self.full.drum_inertia * s.v[self.i_alpha]**2

    def _pedestal_energies(self, s):
        fp = self.full
        return 0.5 * fp.pedestal_mass * ca.dot(s.vP, s.vP), fp.pedestal_mass * self.params.gravity * s.r_P[2]

    def _jib_modal_stiffness(self, s):
        """Elastic energy of the jib's modes, and their modal damping coefficients
        2 zeta sqrt(k_i m_i); sets the modal stiffness, mass and frequencies."""
        md, h, m = self.cantilever, self.half, self.m
        EI = [self.EI_luffing_plane] * h + [self.EI_slewing_plane] * h
        k_modal = np.array([EI[i] * md.int_curv[s.k_of[i], s.k_of[i]] for i in range(m)])
        m_modal = np.array([self.mass_per_length * md.int_phi_phi[s.k_of[i], s.k_of[i]] for i in range(m)])
        c_modal = 2 * self.full.material.damping_ratio * np.sqrt(k_modal * m_modal)
        self.modal_stiffness, self.modal_mass = k_modal, m_modal
        self.jib_frequencies = np.sqrt(k_modal / m_modal)
        return 0.5 * ca.dot(ca.DM(k_modal), s.qJ**2), c_modal

    def _drive_springs(self, s, Qnc):
        """Each drive coordinate pulled toward its command by a parallel spring and damper,
        on top of its static preload; adds the drive forces to Qnc."""
        springs = [getattr(self.full, nm) for nm in DRIVE_NAMES]
        s.kd = ca.DM([sp.stiffness for sp in springs])
        bd = ca.DM([sp.damping for sp in springs])
        qd_idx = list(self.drive_index)
        s.qdrv = ca.vertcat(*[s.q[i] for i in qd_idx])
        vdrv = ca.vertcat(*[s.v[i] for i in qd_idx])
        drive_force = s.preload + s.kd * (s.cmd - s.qdrv) + bd * (s.cmd_rate - vdrv)
        for j, i in enumerate(qd_idx):
            Qnc[6 + i] += drive_force[j]

    def _rope(self, s):
        """Rope from D to the load, paid in by the drum: tension only, stiffness EA over the
        unstretched length; returns its generalised force with the sign of a reaction."""
        P = self.params
        s.span = s.r_D - s.rL
        L_DL = ca.norm_2(s.span)
        length = L_DL + P.drum_radius * s.alpha                 # varying part of the stretch
        s.stretch = length + P.element_length - s.L0
        stretch_rate = s.d(length)
        s.c_rope = P.rope_EA / (s.L0 - P.drum_radius * s.alpha)
        s.tension_raw = s.c_rope * s.stretch + s.b_rope * stretch_rate
        s.tension = ca.fmax(0.0, s.tension_raw)
        return s.tension * ca.gradient(length, s.Q)

    def _drag_and_jib_damping(self, s, Qnc, c_modal):
        """Horizontal linear drag on the load, modal damping on the jib's modes."""
        m, v = self.m, s.v
        Qnc[6 + 5 + m] -= self.params.drag * v[5 + m]
        Qnc[6 + 6 + m] -= self.params.drag * v[6 + m]
        for i in range(m):
            Qnc[6 + 2 + i] -= c_modal[i] * v[2 + i]

    @staticmethod
    def _lagrange_equations(s, T, V, Qnc):
        """E = d/dt dT/dq' - dT/dq + dV/dq - Q_nc: the non-base rows (zero along a motion) and
        the base rows (the generalised reactions R_gen)."""
        p_mom = ca.gradient(T, s.Qd)
        E = (ca.jtimes(p_mom, ca.vertcat(s.Q, s.Qd), ca.vertcat(s.Qd, s.Qdd)) - ca.gradient(T, s.Q)
             + ca.gradient(V, s.Q) - Qnc)
        return E[6:], E[:6]

    def _base_reactions(self, s):
        """R_gen -> force and moment about the deck origin: R_gen = G^T M for the Euler angles."""
        pitch, yaw = s.QA[4], s.QA[5]          # the roll axis is the last in R = Rz Ry Rx
        Gm = ca.horzcat(ca.mtimes(ca.mtimes(_rz(yaw), _ry(pitch)), s.e1), ca.mtimes(_rz(yaw), s.e2), s.e3)
        return ca.vertcat(s.EA_[0:3], ca.solve(Gm.T, s.EA_[3:6]))

    def _newmark_functions(self, s):
        """The average-acceleration step residual in a_{n+1} and its Jacobian (one packed
        input: no call overhead), the equations of motion and the mass matrix."""
        n, a = self.n, s.a
        hs = ca.SX.sym("h")
        qp, vp = ca.SX.sym("qp", n), ca.SX.sym("vp", n)
        q1, v1 = newmark_update(qp, vp, a, hs)
        En_step = ca.substitute(s.En, ca.vertcat(s.q, s.v), ca.vertcat(q1, v1))
        packed = ca.vertcat(a, qp, vp, hs, s.base, s.drv, s.par)
        self._residual = _Buffered(ca.Function("residual", [packed], [ca.cse(En_step)]))
        self._jacobian = _Buffered(ca.Function("jacobian", [packed], [ca.cse(ca.jacobian(En_step, a))]))
        self._eom = ca.Function("eom", [s.q, s.v, a, s.base, s.drv, s.par], [s.En])
        self._mass = ca.Function("mass", [s.q, s.base, s.par], [ca.jacobian(s.En, a)])

    def _energy_terms(self, s, T, V):
        """T, V, the drive springs' and the rope's energy, and the power by which the rope's
        stiffness changing with alpha alters E = T + V + V_drive + V_rope, which is conserved
        without damping but for it: dE/dt = 1/2 dc_l/dalpha alpha' stretch_+^2. The deck-fixed
        pedestal's kinetic energy is part of T (zero with the deck at rest)."""
        V_drive = ca.sum1(0.5 * s.kd * (s.qdrv - s.cmd)**2 - s.preload * s.qdrv)
        V_rope = 0.5 * s.c_rope * ca.fmax(0.0, s.stretch)**2
        rope_power = 0.5 * ca.jacobian(s.c_rope, s.alpha) * s.v[self.i_alpha] * ca.fmax(0.0, s.stretch)**2
        return ca.vertcat(T, V, V_drive, V_rope, rope_power)

    def _momenta(self, s):
        """Momentum and angular momentum about the inertial origin (the drum's own spin excluded:
        it is not coupled to the base in T) and the weight's moment, to check the reactions
        against Newton-Euler: dP/dt = F_R + W + F_drag, dH/dt = M_R + p_D x F_R + M_W + r_L x F_drag."""
        P, fp, m = self.params, self.full, self.m
        L, mu = P.jib_length, self.mass_per_length
        A0, A1, A0d, A1d, B, Bd, I1, I2, I3 = s.A0, s.A1, s.A0d, s.A1d, s.B, s.Bd, s.I1, s.I2, s.I3
        X = ca.cross
        mom = (mu * (L * A0d + L**2 / 2 * A1d + sum((I1[i] * Bd[i] for i in range(m)), ca.SX.zeros(3)))
               + fp.element_mass * s.vE + P.load_mass * s.vL + fp.pedestal_mass * s.vP)
        H = mu * (L * X(A0, A0d) + L**2 / 2 * (X(A0, A1d) + X(A1, A0d)) + L**3 / 3 * X(A1, A1d))
        for i in range(m):
            H += mu * (I1[i] * (X(A0, Bd[i]) + X(B[i], A0d)) + I2[i] * (X(A1, Bd[i]) + X(B[i], A1d)))
            for j in range(m):
                if I3[i, j] != 0.0:
                    H += mu * I3[i, j] * X(B[i], Bd[j])
        H += (fp.element_mass * X(s.r_E, s.vE) + self.element_inertia * X(s.u, s.ud) + P.load_mass * X(s.rL, s.vL)
              + fp.pedestal_mass * X(s.r_P, s.vP))
        down = ca.DM([0, 0, -P.gravity])
        first = (mu * (L * A0 + L**2 / 2 * A1 + sum((I1[i] * B[i] for i in range(m)), ca.SX.zeros(3)))
                 + fp.element_mass * s.r_E + P.load_mass * s.rL + fp.pedestal_mass * s.r_P)
        return mom, H, X(first, down)

    def _output_functions(self, s, energy, momenta):
        """The recorded outputs, the static rows of the equations, and the element end D."""
        n = self.n
        mom, H, M_W = momenta
        tip_world = ca.mtimes(s.R_B, s.deflection)
        outs = ca.vertcat(s.rL, s.r_D, s.r_G, s.tension, s.tension_raw, s.stretch, tip_world,
                          s.qdrv - s.cmd, self._base_reactions(s), energy, s.EA_, s.vL, mom, H, M_W,
                          ca.cross(s.p_D, s.EA_[0:3]))
        self._out_names = (["load_x", "load_y", "load_z", "D_x", "D_y", "D_z", "G_x", "G_y", "G_z",
                            "rope_tension", "rope_tension_raw", "rope_stretch",
                            "tip_dx", "tip_dy", "tip_dz"]
                           + [f"error_{nm}" for nm in DRIVE_NAMES] + list(REACTION_NAMES)
                           + ["kinetic_energy", "potential_energy", "drive_spring_energy", "rope_energy",
                              "rope_stiffness_power"]
                           + [f"R_gen_{nm}" for nm in BASE_NAMES] + ["load_vx", "load_vy", "load_vz"]
                           + [f"{k}_{c}" for k in ("momentum", "angular_momentum", "weight_moment",
                                                   "reaction_transfer") for c in "xyz"])
        self._outputs = ca.Function("outputs", [s.q, s.v, s.a, s.base, s.drv, s.par], [ca.cse(outs)])
        self._static_rows = ca.Function("static", [s.q, s.base, s.drv, s.par],
                                        [ca.substitute(s.En, ca.vertcat(s.v, s.a), ca.DM.zeros(2 * n))])
        self._rD = ca.Function("rD", [s.q, s.v, s.base, s.par],
                               [s.r_D, s.d(s.r_D), ca.jtimes(s.r_D, s.q, s.v), s.span, s.rho])

    def _deck_motion_function(self):
        """alpha_A(t), its rate and acceleration, from the vessel motion."""
        t = ca.SX.sym("t")
        qa = ca.vertcat(*[x + 0 * t for x in self.motion.dof(t)])
        va = ca.jacobian(qa, t)
        return ca.Function("base_t", [t], [ca.vertcat(qa, va, ca.jacobian(va, t))])

    def base_motion(self, times):
        """(len(times), 18): q_A, q_A', q_A'' at the given times."""
        times = np.atleast_1d(np.asarray(times, float))
        return np.asarray(self._base_of_t.map(times.size)(times.reshape(1, -1))).T

    def _par(self, L0=None, mount=None, preload=None, b_rope=None):
        return np.concatenate([[self.L0 if L0 is None else L0],
                               self.mount if mount is None else mount,
                               self.preload if preload is None else preload,
                               [self.rope_damping if b_rope is None else b_rope]])

    # ---- statics ------------------------------------------------------------------------
    def _static(self, t0=0.0):
        """Static equilibrium at the deck pose alpha_A(t0) (deck at rest), drives at their
        commands (zero for alpha, gamma, theta): the jib deflected by its weight and the
        hanging element and load; L_0 so the load hangs at the simplified model's depth; the
        hinge frame mounted level in that state; the drive preloads P_j that hold it."""
        P, m = self.params, self.m
        base = self.base_motion([t0])[0].copy()
        base[6:] = 0.0
        cmd = np.array([P.slewing_angle, P.luffing_angle, 0.0, 0.0, 0.0])
        drv = np.concatenate([cmd, np.zeros(5)])
        q = np.zeros(self.n)
        q[self.drive_index] = cmd
        # the load under the rigid model's D, rope length from the simplified model's rule
        from .model import rest_geometry
        r_D0, r_L0, L0, c0, b0 = rest_geometry(P, self.motion)
        q[self.i_load] = r_L0
        self.L0, self.mount, self.preload = L0, np.zeros(2), np.zeros(5)
        self.rope_damping = b0
        free = list(range(2, 2 + m)) + [5 + m, 6 + m]             # modes, x_L, y_L; and L0, mount
        rows = list(range(2, 2 + m)) + [5 + m, 6 + m, 7 + m]
        for it in range(30):
            par = self._par()
            E = np.asarray(self._static_rows(q, base, drv, par)).ravel()[rows]
            _, _, _, _, rho = (np.asarray(x).ravel() for x in self._rD(q, np.zeros(self.n), base, par))
            res = np.concatenate([E / (P.load_mass * P.gravity), self.mount - rho[1:]])
            # Jacobian by finite differences (statics only, 6+m unknowns)
            x0 = np.concatenate([q[free], [self.L0], self.mount])
            J = np.empty((res.size, x0.size))
            for j in range(x0.size):
                dx = 1e-7 * max(1.0, abs(x0[j]))
                J[:, j] = (self._static_residual(x0 + dx * np.eye(x0.size)[j], q, free, rows, base, drv) - res) / dx
            step = np.linalg.solve(J, -res)
            x0 = x0 + step
            q[free] = x0[:len(free)]
            self.L0, self.mount = x0[len(free)], x0[len(free) + 1:]
            if np.abs(step).max() < 1e-13 * max(1.0, np.abs(x0).max()):
                break
        self.rope_damping = 2.0 * P.rope_damping_ratio * np.sqrt(P.rope_EA / self.L0 * P.load_mass)
        par = self._par()
        E = np.asarray(self._static_rows(q, base, drv, par)).ravel()
        self.preload = E[self.drive_index].copy()           # what each drive must supply
        self.q_static, self.static_base = q, base
        self.static_iterations = it + 1
        out = self.evaluate(q[None], np.zeros((1, self.n)), np.zeros((1, self.n)), base[None], drv[None])
        self.static_outputs = {k: float(v[0]) for k, v in out.items()}

    def _static_residual(self, x, q, free, rows, base, drv):
        P, nf = self.params, len(free)
        qq = q.copy()
        qq[free] = x[:nf]
        par = self._par(L0=x[nf], mount=x[nf + 1:])
        E = np.asarray(self._static_rows(qq, base, drv, par)).ravel()[rows]
        _, _, _, _, rho = (np.asarray(y).ravel() for y in self._rD(qq, np.zeros(self.n), base, par))
        return np.concatenate([E / (P.load_mass * P.gravity), x[nf + 1:] - rho[1:]])

    # ---- outputs --------------------------------------------------------------------------
    def evaluate(self, q, v, a, base, drv):
        """Outputs (dict of arrays) at states q, v, a (k, n), base (k, 18), drive commands (k, 10)."""
        k = q.shape[0]
        par = np.repeat(self._par()[:, None], k, axis=1)
        Y = np.asarray(self._outputs.map(k)(q.T, v.T, a.T, base.T, drv.T, par))
        out = {name: Y[i] for i, name in enumerate(self._out_names)}
        out["dynamic_coefficient"] = out["rope_tension"] / (self.params.load_mass * self.params.gravity)
        out["eta"] = out["dynamic_coefficient"]                                      # (10.58)
        return out

    def mass_matrix(self, q=None, base=None):
        """A of (10.47), rows and columns of the non-base coordinates."""
        q = self.q_static if q is None else q
        base = self.static_base if base is None else base
        return np.asarray(self._mass(q, base, self._par()))

    @property
    def total_mass(self):
        return self.jib_mass + self.full.element_mass + self.params.load_mass + self.full.pedestal_mass

    def commands(self, drives, times):
        """(len(times), 10): commanded [phi, psi, alpha, gamma, theta] and their rates."""
        P = self.params
        k = len(times)
        out = np.zeros((k, 10))
        out[:, 0], out[:, 1] = P.slewing_angle, P.luffing_angle
        if drives is not None:
            ang, rate = drives(times)
            ang, rate = np.asarray(ang, float).reshape(k, 3), np.asarray(rate, float).reshape(k, 3)
            # drives(t) order (alpha, theta, gamma) -> coordinate order (alpha, gamma, theta)
            out[:, 2:5] = ang[:, [0, 2, 1]]
            out[:, 7:10] = rate[:, [0, 2, 1]]
        return out

    def initial_state(self, base0, drv0):
        """Static deflection relative to the deck, drives at their commands and rates, the load
        moving with D (v_L = v_D + r_B alpha' e, as the simplified model), jib at rest on the deck."""
        q = self.q_static.copy()
        q[self.drive_index] = drv0[:5]
        v = np.zeros(self.n)
        v[self.drive_index] = drv0[5:]
        v[self.i_load] = 0.0
        rD, vD, _, span, _ = (np.asarray(x).ravel() for x in self._rD(q, v, base0, self._par()))
        e = span / np.linalg.norm(span)
        v[self.i_load] = vD + self.params.drum_radius * v[self.i_alpha] * e
        A = self.mass_matrix(q, base0)
        E0 = np.asarray(self._eom(q, v, np.zeros(self.n), base0, drv0, self._par())).ravel()
        a = np.linalg.solve(A, -E0)
        return q, v, a

    # ---- dynamics ---------------------------------------------------------------------------
    def simulate(self, drives=None, horizon=20.0, time_step=None, record_every=None,
                 initial=None, tol=1e-12, max_iter=15, refresh_every=20):
        """Replay drive functions on the basic model.

        drives(t) -> (angles, rates), arrays (len(t), 3) in the order (alpha, theta, gamma)
        (e.g. :func:`drives_from_result`); None: idle (all zero). ``initial``: optional
        (q, v) to start from instead of the consistent start. Returns a dict of arrays over
        the recorded times (every ``record_every`` steps, default every 0.025 s). The Newton
        iteration stops when the correction moves q_{n+1} by at most ``tol`` (m or rad).

        Keys (SI): t; load_x, load_y, load_z (and load_v*); D_*, G_* (points D, G);
        rope_tension S (clipped at 0), rope_tension_raw, eta = dynamic_coefficient (10.58);
        error_{slewing,luffing,drum,gamma,theta} = q_j - c_j (rad) and command_{drum,theta,
        gamma}; tip_dx, tip_dy, tip_dz (elastic tip displacement, inertial axes),
        tip_deflection (its norm), tip_deflection_dynamic (norm of the change from the
        static state), tip_transverse / tip_lateral (along e3 / e2, jib axes);
        F_x .. M_z and ``reactions`` (k, 6): R^(A) of (10.46), inertial axes, moment about
        the deck origin; energy terms; momentum / angular_momentum; q, v, a (k, 8 + m);
        stats (time step, steps, wall time, Newton iterations)."""
        h = float(time_step or self.full.time_step)
        n_steps = int(round(horizon / h))
        h = horizon / n_steps
        times = np.linspace(0.0, horizon, n_steps + 1)
        base = self.base_motion(times)
        drv = self.commands(drives, times)
        par = self._par()
        if initial is None:
            q, v, a = self.initial_state(base[0], drv[0])
        else:
            q, v = (np.array(x, float) for x in initial)
            A = self.mass_matrix(q, base[0])
            a = np.linalg.solve(A, -np.asarray(self._eom(q, v, np.zeros(self.n), base[0], drv[0], par)).ravel())
        every = record_every or max(1, int(round(0.025 / h)))
        rec_idx = list(range(0, n_steps + 1, every))
        if rec_idx[-1] != n_steps:
            rec_idx.append(n_steps)
        rec = {0: (q.copy(), v.copy(), a.copy())}
        res_f, jac_f = self._residual, self._jacobian
        n = self.n
        x = res_f.arg                                # packed input [a, qp, vp, h, base, drv, par]
        jac_f.arg = x
        jac_f.bind()
        x[3 * n] = h
        x[3 * n + 29:] = par
        a1, qp, vp = x[:n], x[n:2 * n], x[2 * n:3 * n]
        bk, dk = x[3 * n + 1:3 * n + 19], x[3 * n + 19:3 * n + 29]
        lu, since, total_it, refreshes, max_it_used = None, 10**9, 0, 0, 0
        t_wall = _time.perf_counter()
        for k in range(1, n_steps + 1):
            qp[:], vp[:] = newmark_predictor(q, v, a, h)
            bk[:], dk[:] = base[k], drv[k]
            a1[:] = a
            converged = False
            for attempt in range(2):
                if attempt == 1:
                    a1[:] = a                    # start again from the predictor, fresh Jacobian
                if lu is None or since >= refresh_every or attempt == 1:
                    lu = sla.lu_factor(jac_f().reshape(n, n, order="F"), check_finite=False)
                    since, refreshes = 0, refreshes + 1
                for it in range(1, max_iter + 1):
                    da = sla.lu_solve(lu, res_f(), check_finite=False)
                    a1 -= da
                    total_it += 1
                    if np.abs(da).max() * h * h / 4 <= tol:      # the step's position change
                        converged = True
                        break
                max_it_used = max(max_it_used, it)
                if converged:
                    break
            if not converged:
                raise RuntimeError(f"FlexibleJibCrane: Newton iteration did not converge at t = {times[k]:.4f} s")
            since += 1
            if it > 6:
                since = refresh_every           # slowing down: refresh before the next step
            a = a1.copy()
            q, v = newmark_update(qp, vp, a, h)
            if k % every == 0 or k == n_steps:
                rec[k] = (q.copy(), v.copy(), a.copy())
        wall = _time.perf_counter() - t_wall
        idx = np.array(rec_idx)
        Q = np.array([rec[k][0] for k in rec_idx])
        Vv = np.array([rec[k][1] for k in rec_idx])
        Aa = np.array([rec[k][2] for k in rec_idx])
        out = self.evaluate(Q, Vv, Aa, base[idx], drv[idx])
        out["t"] = times[idx]
        out["q"], out["v"], out["a"] = Q, Vv, Aa
        for j, nm in enumerate(("drum", "theta", "gamma")):
            out[f"command_{nm}"] = drv[idx][:, [2, 4, 3][j]]
        out["tip_deflection"] = np.sqrt(out["tip_dx"]**2 + out["tip_dy"]**2 + out["tip_dz"]**2)
        h2 = self.half
        out["tip_transverse"] = Q[:, 2:2 + h2].sum(axis=1)        # along e3 (luffing plane), m
        out["tip_lateral"] = Q[:, 2 + h2:2 + 2 * h2].sum(axis=1)  # along e2 (slewing plane), m
        s = self.static_outputs
        out["tip_deflection_dynamic"] = np.sqrt((out["tip_dx"] - s["tip_dx"])**2 + (out["tip_dy"] - s["tip_dy"])**2
                                                + (out["tip_dz"] - s["tip_dz"])**2)
        out["modal_coordinates"] = Q[:, self.i_modes]
        out["reactions"] = np.column_stack([out[nm] for nm in REACTION_NAMES])
        out["energy"] = (out["kinetic_energy"] + out["potential_energy"] + out["drive_spring_energy"]
                         + out["rope_energy"])
        out["stats"] = {"time_step_s": h, "steps": n_steps, "wall_s": wall,
                        "newton_iterations_per_step": total_it / n_steps,
                        "jacobian_refreshes": refreshes, "max_iterations_in_a_step": max_it_used}
        return out
