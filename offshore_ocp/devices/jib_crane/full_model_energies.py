"""The flexible jib crane's energies and forces (``full_model.py``): T and V of each body,
the jib's modal stiffness and damping, the drive springs, the rope, the drag, Lagrange's
equations by AD, and the energy and momentum checks, from the kinematics of
``full_model_kinematics.py``."""
import casadi as ca
import numpy as np

from .full_model_parameters import DRIVE_NAMES


def jib_energies(crane, s):
    """T and V of the uniform jib from the modal integrals of its deflection shapes."""
    L, mu, g = crane.params.jib_length, crane.mass_per_length, crane.params.gravity
    A0d, A1d, Bd, I1, I2, I3 = s.A0d, s.A1d, s.Bd, s.I1, s.I2, s.I3
    T_jib = L * ca.dot(A0d, A0d) + L**2 * ca.dot(A0d, A1d) + L**3 / 3 * ca.dot(A1d, A1d)
    for i in range(crane.m):
        T_jib += 2 * I1[i] * ca.dot(A0d, Bd[i]) + 2 * I2[i] * ca.dot(A1d, Bd[i])
        for j in range(crane.m):
            if I3[i, j] != 0.0:
                T_jib += I3[i, j] * ca.dot(Bd[i], Bd[j])
    T_jib = 0.5 * mu * T_jib
    V_jib = mu * g * (L * s.A0[2] + L**2 / 2 * s.A1[2] + sum(I1[i] * s.B[i][2] for i in range(crane.m)))
    return T_jib, V_jib


def element_energies(crane, s):
    fp = crane.full
    T_el = 0.5 * fp.element_mass * ca.dot(s.vE, s.vE) + 0.5 * crane.element_inertia * ca.dot(s.ud, s.ud)
    return T_el, fp.element_mass * crane.params.gravity * s.r_E[2]


def load_energies(crane, s):
    P = crane.params
    return 0.5 * P.load_mass * ca.dot(s.vL, s.vL), P.load_mass * P.gravity * s.rL[2]


def drum_energy(crane, s):
    return 0.5 * crane.full.drum_inertia * s.v[crane.i_alpha]**2


def pedestal_energies(crane, s):
    fp = crane.full
    return 0.5 * fp.pedestal_mass * ca.dot(s.vP, s.vP), fp.pedestal_mass * crane.params.gravity * s.r_P[2]


def jib_modal_stiffness(crane, s):
    """Elastic energy of the jib's modes, and their modal damping coefficients
    2 zeta sqrt(k_i m_i); sets the modal stiffness, mass and frequencies."""
    md, h, m = crane.cantilever, crane.half, crane.m
    EI = [crane.EI_luffing_plane] * h + [crane.EI_slewing_plane] * h
    k_modal = np.array([EI[i] * md.int_curv[s.k_of[i], s.k_of[i]] for i in range(m)])
    m_modal = np.array([crane.mass_per_length * md.int_phi_phi[s.k_of[i], s.k_of[i]] for i in range(m)])
    c_modal = 2 * crane.full.material.damping_ratio * np.sqrt(k_modal * m_modal)
    crane.modal_stiffness, crane.modal_mass = k_modal, m_modal
    crane.jib_frequencies = np.sqrt(k_modal / m_modal)
    return 0.5 * ca.dot(ca.DM(k_modal), s.qJ**2), c_modal


def drive_springs(crane, s, Qnc):
    """Each drive coordinate pulled toward its command by a parallel spring and damper,
    on top of its static preload; adds the drive forces to Qnc."""
    springs = [getattr(crane.full, nm) for nm in DRIVE_NAMES]
    s.kd = ca.DM([sp.stiffness for sp in springs])
    bd = ca.DM([sp.damping for sp in springs])
    qd_idx = list(crane.drive_index)
    s.qdrv = ca.vertcat(*[s.q[i] for i in qd_idx])
    vdrv = ca.vertcat(*[s.v[i] for i in qd_idx])
    drive_force = s.preload + s.kd * (s.cmd - s.qdrv) + bd * (s.cmd_rate - vdrv)
    for j, i in enumerate(qd_idx):
        Qnc[6 + i] += drive_force[j]


def rope(crane, s):
    """Rope from D to the load, paid in by the drum: tension only, stiffness EA over the
    unstretched length; returns its generalised force with the sign of a reaction."""
    P = crane.params
    s.span = s.r_D - s.rL
    L_DL = ca.norm_2(s.span)
    length = L_DL + P.drum_radius * s.alpha                 # varying part of the stretch
    s.stretch = length + P.element_length - s.L0
    stretch_rate = s.d(length)
    s.c_rope = P.rope_EA / (s.L0 - P.drum_radius * s.alpha)
    s.tension_raw = s.c_rope * s.stretch + s.b_rope * stretch_rate
    s.tension = ca.fmax(0.0, s.tension_raw)
    return s.tension * ca.gradient(length, s.Q)


def drag_and_jib_damping(crane, s, Qnc, c_modal):
    """Horizontal linear drag on the load, modal damping on the jib's modes."""
    m, v = crane.m, s.v
    Qnc[6 + 5 + m] -= crane.params.drag * v[5 + m]
    Qnc[6 + 6 + m] -= crane.params.drag * v[6 + m]
    for i in range(m):
        Qnc[6 + 2 + i] -= c_modal[i] * v[2 + i]


def lagrange_equations(s, T, V, Qnc):
    """E = d/dt dT/dq' - dT/dq + dV/dq - Q_nc: the non-base rows (zero along a motion) and
    the base rows (the generalised reactions R_gen)."""
    p_mom = ca.gradient(T, s.Qd)
    E = (ca.jtimes(p_mom, ca.vertcat(s.Q, s.Qd), ca.vertcat(s.Qd, s.Qdd)) - ca.gradient(T, s.Q)
         + ca.gradient(V, s.Q) - Qnc)
    return E[6:], E[:6]


def energy_terms(crane, s, T, V):
    """T, V, the drive springs' and the rope's energy, and the power by which the rope's
    stiffness changing with alpha alters E = T + V + V_drive + V_rope, which is conserved
    without damping but for it: dE/dt = 1/2 dc_l/dalpha alpha' stretch_+^2. The deck-fixed
    pedestal's kinetic energy is part of T (zero with the deck at rest)."""
    V_drive = ca.sum1(0.5 * s.kd * (s.qdrv - s.cmd)**2 - s.preload * s.qdrv)
    V_rope = 0.5 * s.c_rope * ca.fmax(0.0, s.stretch)**2
    rope_power = 0.5 * ca.jacobian(s.c_rope, s.alpha) * s.v[crane.i_alpha] * ca.fmax(0.0, s.stretch)**2
    return ca.vertcat(T, V, V_drive, V_rope, rope_power)


def momenta(crane, s):
    """Momentum and angular momentum about the inertial origin (the drum's own spin excluded:
    it is not coupled to the base in T) and the weight's moment, to check the reactions
    against Newton-Euler: dP/dt = F_R + W + F_drag, dH/dt = M_R + p_D x F_R + M_W + r_L x F_drag."""
    P, fp, m = crane.params, crane.full, crane.m
    L, mu = P.jib_length, crane.mass_per_length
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
    H += (fp.element_mass * X(s.r_E, s.vE) + crane.element_inertia * X(s.u, s.ud) + P.load_mass * X(s.rL, s.vL)
          + fp.pedestal_mass * X(s.r_P, s.vP))
    down = ca.DM([0, 0, -P.gravity])
    first = (mu * (L * A0 + L**2 / 2 * A1 + sum((I1[i] * B[i] for i in range(m)), ca.SX.zeros(3)))
             + fp.element_mass * s.r_E + P.load_mass * s.rL + fp.pedestal_mass * s.r_P)
    return mom, H, X(first, down)
