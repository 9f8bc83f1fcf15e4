"""The flexible jib crane's kinematics (``full_model.py``): its symbols and the positions
and velocities of the jib, the auxiliary element, the load and the pedestal, built on a
SimpleNamespace ``s`` of CasADi SX expressions that ``full_model_energies.py`` reads."""
from types import SimpleNamespace

import casadi as ca
import numpy as np

from ...motion import deck_rotation
from .model import element_end


def skew(v):
    return ca.vertcat(ca.horzcat(0, -v[2], v[1]), ca.horzcat(v[2], 0, -v[0]), ca.horzcat(-v[1], v[0], 0))


def cayley(rho):
    """Exact rotation for a small rotation vector rho (angle 2 atan(|rho|/2) ~ |rho|)."""
    S = skew(rho)
    return ca.SX.eye(3) + 4.0 / (4.0 + ca.dot(rho, rho)) * (S + ca.mtimes(S, S) / 2.0)


def rz(a):
    c, s = ca.cos(a), ca.sin(a)
    return ca.vertcat(ca.horzcat(c, -s, 0), ca.horzcat(s, c, 0), ca.horzcat(0, 0, 1))


def ry(a):
    c, s = ca.cos(a), ca.sin(a)
    return ca.vertcat(ca.horzcat(c, 0, s), ca.horzcat(0, 1, 0), ca.horzcat(-s, 0, c))


def np_rot(phi, psi):
    c, s, cp, sp = np.cos(phi), np.sin(phi), np.cos(psi), np.sin(psi)
    rz = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])
    ry = np.array([[cp, 0, -sp], [0, 1.0, 0], [sp, 0, cp]])        # Ry(-psi)
    return rz @ ry


def symbols(crane):
    """Base pose, rate, acceleration q_A, q_A', q_A'' (6 each); q, q', q'' of the 8 + m
    other coordinates; drive commands and rates; the parameters L0, hinge mounting
    rotation (2), drive preloads (5), rope damping; d(X), the time derivative of X."""
    n, m = crane.n, crane.m
    s = SimpleNamespace()
    s.QA, s.VA, s.AA = (ca.SX.sym(nm, 6) for nm in ("qA", "vA", "aA"))
    s.q, s.v, s.a = (ca.SX.sym(nm, n) for nm in ("q", "v", "a"))
    s.cmd, s.cmd_rate = ca.SX.sym("c", 5), ca.SX.sym("cd", 5)
    s.L0, s.mount, s.preload, s.b_rope = ca.SX.sym("L0"), ca.SX.sym("mount", 2), ca.SX.sym("P", 5), ca.SX.sym("b")
    s.par = ca.vertcat(s.L0, s.mount, s.preload, s.b_rope)
    s.Q, s.Qd, s.Qdd = ca.vertcat(s.QA, s.q), ca.vertcat(s.VA, s.v), ca.vertcat(s.AA, s.a)
    s.base, s.drv = ca.vertcat(s.QA, s.VA, s.AA), ca.vertcat(s.cmd, s.cmd_rate)
    s.qJ, s.alpha, s.gamma, s.theta = s.q[2:2 + m], s.q[crane.i_alpha], s.q[crane.i_gamma], s.q[crane.i_theta]
    s.rL = s.q[5 + m:8 + m]
    s.d = lambda X: ca.jtimes(X, s.Q, s.Qd)
    return s


def jib_kinematics(crane, s):
    """Deck frame, the jib's frame R_B (slewing phi, luffing psi), its foot A0 and axis A1,
    the modal deflections B_i (luffing-plane modes first) and their modal integrals, the
    tip G and the small rotation rho of the tip's elastic slope."""
    P, md, m, h = crane.params, crane.cantilever, crane.m, crane.half
    s.R_D = deck_rotation(s.QA[3], s.QA[4], s.QA[5])
    s.p_D = s.QA[0:3]
    s.R_B = ca.mtimes(s.R_D, ca.mtimes(rz(s.q[0]), ry(-s.q[1])))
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


def element_kinematics(crane, s):
    """The hinge frame {G} (jib frame, tip slope, mounting), the element's unit vector u
    from G to D, its end D and centre of mass E."""
    P, fp = crane.params, crane.full
    rot_G, _ = P.jib_transform()
    C_G = np_rot(P.slewing_angle, P.luffing_angle).T @ rot_G
    mount_rot = cayley(ca.vertcat(0, s.mount[0], s.mount[1]))
    R_H = ca.mtimes(ca.mtimes(s.R_B, cayley(s.rho)), ca.mtimes(mount_rot.T, ca.DM(C_G)))
    s.u = ca.mtimes(R_H, element_end(s.theta, s.gamma, 1.0))       # unit vector G -> D
    s.r_D = s.r_G + P.element_length * s.u
    s.r_E = s.r_G + fp.element_com * P.element_length * s.u
    s.vE, s.ud = s.d(s.r_E), s.d(s.u)


def load_and_pedestal_kinematics(crane, s):
    """Load velocity; the pedestal's centre of mass, rigid on the deck, and its velocity."""
    s.vL = s.d(s.rL)
    s.r_P = s.p_D + ca.mtimes(s.R_D, ca.DM(crane.pedestal_com))
    s.vP = s.d(s.r_P)


def base_reactions(crane, s):
    """R_gen -> force and moment about the deck origin: R_gen = G^T M for the Euler angles."""
    pitch, yaw = s.QA[4], s.QA[5]          # the roll axis is the last in R = Rz Ry Rx
    Gm = ca.horzcat(ca.mtimes(ca.mtimes(rz(yaw), ry(pitch)), s.e1), ca.mtimes(rz(yaw), s.e2), s.e3)
    return ca.vertcat(s.EA_[0:3], ca.solve(Gm.T, s.EA_[3:6]))


def deck_motion_function(crane):
    """alpha_A(t), its rate and acceleration, from the vessel motion."""
    t = ca.SX.sym("t")
    qa = ca.vertcat(*[x + 0 * t for x in crane.motion.dof(t)])
    va = ca.jacobian(qa, t)
    return ca.Function("base_t", [t], [ca.vertcat(qa, va, ca.jacobian(va, t))])
