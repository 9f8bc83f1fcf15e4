"""A beam along a 3-D polyline, discretised by the classical rigid finite element method.

Section 10.2.1, eqs. (10.15)-(10.28), linear small-displacement form, in the frame of the
``points`` (the frame F of the A-frame; the motion A(t) = T_D T_F of (10.19) comes later).

Division. Straight part k of length l_k is cut into n_k equal pieces of length
Delta_k = l_k / n_k. The flexibility of each piece is lumped into a spring-damping element
(SDE) at its middle. The rigid finite elements (RFEs) are the bodies between consecutive
SDEs: RFE 0 runs from the first point to the first SDE (half a piece), RFE i spans from
SDE i-1 to SDE i (at a corner it is L-shaped: the last half piece of one part plus the
first half piece of the next), the last RFE runs from the last SDE to the end. Hence
n_SDE = sum n_k, n_RFE = n_SDE + 1 and n_q = 6 n_RFE. (The document's Fig. 10.4 counts
"n = n_1 + n_2 + n_3 + 1" for RFEs 0..n; here the RFEs are 0..n_SDE.)

Coordinates (10.16)-(10.17). q_i = [x, y, z, phi, theta, psi] of RFE i: the small
displacement u_i of its reference point o_i and its small rotation vector phi_i, both in
the global frame. o_i is the RFE's centre of mass, so M_i has no translation-rotation
coupling and gravity gives forces only (10.27)-(10.28). A material point r of RFE i moves
by u_i + phi_i x (r - o_i), the linear part of T_i = I + sum D_j q_ij (10.17).

Equations: M q'' + L q' + K q = Q + D R, with (10.23) M block-diagonal, (10.24)-(10.26)
K = sum_SDE B^T C B and L = beta K, Q the generalised forces (gravity, point forces) and
D^T q = 0 the linear constraints (clamps, pins, hinges) with multipliers R.
"""
import numpy as np
import scipy.linalg

from .section import Material, Section

GRAVITY = 9.81
RIGID_SHEAR_FACTOR = 1.0e4   # kappa used for shear_factor=None ("rigid shear", Euler-Bernoulli)
DOF_NAMES = ("x", "y", "z", "phi", "theta", "psi")


def skew(v):
    """[v]_x with [v]_x w = v x w."""
    x, y, z = v
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def section_axes(tangent, up):
    """Columns e1, e2, e3: e1 the unit tangent, e3 the part of ``up`` normal to e1, e2 = e3 x e1.

    If ``up`` is (nearly) parallel to the tangent, the global x axis is used instead of
    it (the global y axis if the tangent is along x)."""
    e1 = np.asarray(tangent, float) / np.linalg.norm(tangent)
    for ref in (np.asarray(up, float), np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])):
        e3 = ref - (ref @ e1) * e1
        if np.linalg.norm(e3) > 1e-6 * max(np.linalg.norm(ref), 1e-300):
            e3 /= np.linalg.norm(e3)
            return np.column_stack([e1, np.cross(e3, e1), e3])
    raise ValueError("section_axes: no reference direction")


class RfeChain:
    """Beam with centreline the polyline through ``points``, divided into RFEs and SDEs.

    points: (m, 3), m >= 2, in the global frame. elements_per_segment: int or one int per
    straight part (the number n_k of SDEs of that part). up: (3,) or one per part, fixes the
    section axes (see :func:`section_axes`); section ``width`` is along e2, ``height`` along e3.
    shear_factor: None for rigid shear (kappa = RIGID_SHEAR_FACTOR, Euler-Bernoulli), else
    the shear coefficient kappa of the section (shear stiffness kappa G A / Delta).
    rotary_inertia: include the section's rotary inertia density * I_y, I_z about the
    transverse axes (Rayleigh beam); False gives the Euler-Bernoulli mass distribution.
    The rotary inertia density * I_p about the beam axis is always kept (torsion needs it).
    """

    def __init__(self, points, section: Section, material: Material, elements_per_segment,
                 up=(0.0, 0.0, 1.0), shear_factor=None, rotary_inertia=True):
        pts = np.asarray(points, float)
        if pts.ndim != 2 or pts.shape[1] != 3 or len(pts) < 2:
            raise ValueError("RfeChain: points must be an (m, 3) array with m >= 2")
        seg = np.diff(pts, axis=0)
        lengths = np.linalg.norm(seg, axis=1)
        if np.any(lengths <= 0.0):
            raise ValueError("RfeChain: consecutive points must differ")
        n_seg = len(seg)
        n_k = np.broadcast_to(np.asarray(elements_per_segment, int), (n_seg,)).copy()
        if np.any(n_k < 1):
            raise ValueError("RfeChain: elements_per_segment must be >= 1")
        ups = np.broadcast_to(np.asarray(up, float), (n_seg, 3))
        self.points, self.section, self.material = pts, section, material
        self.elements_per_segment = n_k
        self.segment_lengths = lengths
        self.segment_axes = [section_axes(seg[k], ups[k]) for k in range(n_seg)]
        self.vertex_arclength = np.concatenate([[0.0], np.cumsum(lengths)])
        self.length = float(self.vertex_arclength[-1])
        self.shear_factor = RIGID_SHEAR_FACTOR if shear_factor is None else float(shear_factor)
        self.rotary_inertia = bool(rotary_inertia)

        # pieces -> SDEs at their middles; half pieces -> RFE parts
        sde_pts, sde_s, sde_len, sde_axes, sde_seg = [], [], [], [], []
        parts = [[]]                                   # parts[i]: (start, end, axes) of RFE i
        for k in range(n_seg):
            d = lengths[k] / n_k[k]
            e1 = seg[k] / lengths[k]
            for j in range(n_k[k]):
                a = pts[k] + j * d * e1
                s = a + 0.5 * d * e1
                parts[-1].append((a, s, self.segment_axes[k]))   # first half: RFE before SDE
                parts.append([(s, a + d * e1, self.segment_axes[k])])   # second half: after
                sde_pts.append(s)
                sde_s.append(self.vertex_arclength[k] + (j + 0.5) * d)
                sde_len.append(d)
                sde_axes.append(self.segment_axes[k])
                sde_seg.append(k)
        self.rfe_parts = parts
        self.sde_points = np.array(sde_pts)
        self.sde_arclength = np.array(sde_s)
        self.sde_lengths = np.array(sde_len)
        self.sde_axes = np.array(sde_axes)
        self.sde_segment = np.array(sde_seg)
        self.n_sde = len(sde_pts)
        self.n_rfe = self.n_sde + 1
        self.n_q = 6 * self.n_rfe

        self._mass_properties()
        self._stiffness()
        self.rayleigh_alpha, self.rayleigh_beta = 0.0, None

    # ---- mass (10.20)-(10.23) -------------------------------------------------------
    def _mass_properties(self):
        A, rho = self.section.A, self.material.density
        f = 1.0 if self.rotary_inertia else 0.0
        masses, centres, inertias = [], [], []
        for parts in self.rfe_parts:
            ms, cs, Js = [], [], []
            for a, b, R in parts:
                ell = np.linalg.norm(b - a)
                m = rho * A * ell
                # uniform bar: rotary rho I_p about e1; m ell^2/12 + rho I about e2, e3
                Jloc = np.diag([rho * self.section.I_p * ell,
                                m * ell ** 2 / 12.0 + f * rho * self.section.I_y * ell,
                                m * ell ** 2 / 12.0 + f * rho * self.section.I_z * ell])
                ms.append(m), cs.append(0.5 * (a + b)), Js.append(R @ Jloc @ R.T)
            m_i = sum(ms)
            o_i = sum(m * c for m, c in zip(ms, cs)) / m_i
            J_i = sum(J + m * ((d @ d) * np.eye(3) - np.outer(d, d))   # parallel axes
                      for m, c, J in zip(ms, cs, Js) for d in [c - o_i])
            masses.append(m_i), centres.append(o_i), inertias.append(J_i)
        self.masses = np.array(masses)
        self.centres = np.array(centres)          # o_i: reference point = centre of mass
        self.inertias = np.array(inertias)        # J_i about o_i, global axes
        self.mass_matrix = scipy.linalg.block_diag(
            *[np.block([[m * np.eye(3), np.zeros((3, 3))], [np.zeros((3, 3)), J]])
              for m, J in zip(self.masses, self.inertias)])

    @property
    def total_mass(self):
        return float(self.masses.sum())

    # ---- stiffness (10.24), (10.26.1) --------------------------------------------------
    def sde_stiffness(self, j):
        """C_j (6 x 6) in the SDE's axes (e1, e2, e3): diag(EA, kGA, kGA, GJ_t, EI_y, EI_z)/Delta."""
        E, G, sec = self.material.E, self.material.G, self.section
        kGA = self.shear_factor * G * sec.A
        return np.diag([E * sec.A, kGA, kGA, G * sec.J_t, E * sec.I_y, E * sec.I_z]) \
            / self.sde_lengths[j]

    def _sde_b(self, j):
        """6 x 12 map from [q_j; q_{j+1}] to [delta; rotation] of SDE j in its own axes."""
        s, R = self.sde_points[j], self.sde_axes[j]
        B = np.zeros((6, 12))
        for side, i in ((-1.0, j), (1.0, j + 1)):
            c = 0 if side < 0 else 6
            B[0:3, c:c + 3] = side * np.eye(3)
            B[0:3, c + 3:c + 6] = -side * skew(s - self.centres[i])  # phi x (s - o) term
            B[3:6, c + 3:c + 6] = side * np.eye(3)
        return scipy.linalg.block_diag(R.T, R.T) @ B

    def _stiffness(self):
        K = np.zeros((self.n_q, self.n_q))
        self._B = [self._sde_b(j) for j in range(self.n_sde)]
        for j, B in enumerate(self._B):
            sl = slice(6 * j, 6 * j + 12)
            K[sl, sl] += B.T @ self.sde_stiffness(j) @ B
        self.stiffness_matrix = 0.5 * (K + K.T)

    def sde_deformation(self, q):
        """(n_SDE, 6): relative displacement and rotation of each SDE in its axes (e1, e2, e3)."""
        q = np.asarray(q, float)
        return np.array([B @ q[6 * j:6 * j + 12] for j, B in enumerate(self._B)])

    def sde_loads(self, q):
        """(n_SDE, 6): [N, V_2, V_3, M_t, M_2, M_3] = C delta in SDE axes: the force and moment
        the part after the SDE exerts on the part before it (N > 0 is tension)."""
        return np.array([self.sde_stiffness(j) @ d for j, d in enumerate(self.sde_deformation(q))])

    # ---- damping (10.25), (10.26.2) ------------------------------------------------------
    def set_rayleigh_damping(self, omega_ref, ratio):
        """L = beta K with beta = 2 ratio / omega_ref: modal damping ratio ``ratio`` at omega_ref,
        growing as ratio * omega / omega_ref for other modes; rigid-body modes stay undamped."""
        self.rayleigh_alpha, self.rayleigh_beta = 0.0, 2.0 * float(ratio) / float(omega_ref)
        return self.rayleigh_beta

    def damping_matrix(self, constraints=None):
        """L_F. Unless set_rayleigh_damping was called, beta puts the material's damping ratio
        on the first flexible mode of the chain under ``constraints`` (free-free if None)."""
        beta = self.rayleigh_beta
        if beta is None:
            omega, _ = self.natural_frequencies(constraints)
            n_rigid = self._n_rigid(constraints)
            beta = 2.0 * self.material.damping_ratio / omega[n_rigid]
        return self.rayleigh_alpha * self.mass_matrix + beta * self.stiffness_matrix

    # ---- forces (10.27)-(10.28) -------------------------------------------------------------
    def gravity_force(self, g=GRAVITY):
        """Generalised gravity force Q_g = -dV_g/dq (g along -z): [0, 0, -m_i g, 0, 0, 0] per RFE,
        translational only because o_i is the centre of mass. (The document's G_F = -Q_g.)"""
        Q = np.zeros(self.n_q)
        Q[2::6] = -self.masses * g
        return Q

    def rigid_translation(self):
        """S (n_q x 3): q = S a is the uniform translation a of the whole beam."""
        S = np.zeros((self.n_q, 3))
        for i in range(self.n_rfe):
            S[6 * i:6 * i + 3] = np.eye(3)
        return S

    def rigid_body_modes(self):
        """(n_q x 6): q = Phi [a; w] is the rigid motion u(r) = a + w x r of the whole beam."""
        Phi = np.zeros((self.n_q, 6))
        for i, o in enumerate(self.centres):
            Phi[6 * i:6 * i + 3, 0:3] = np.eye(3)
            Phi[6 * i:6 * i + 3, 3:6] = -skew(o)
            Phi[6 * i + 3:6 * i + 6, 3:6] = np.eye(3)
        return Phi

    def base_inertia_force(self, a_base):
        """d'Alembert force -M S a for a beam described in a frame translating with acceleration
        a_base (3-vector) relative to inertial space. Equal to gravity_force(g) for
        a_base = (0, 0, g): an upward-accelerating base acts as extra gravity."""
        return -self.mass_matrix @ (self.rigid_translation() @ np.asarray(a_base, float))

    # ---- points on the beam -------------------------------------------------------------------
    def dofs(self, rfe_index):
        """Slice of q holding q_i = [x, y, z, phi, theta, psi] of RFE i."""
        i = self._check(rfe_index)
        return slice(6 * i, 6 * i + 6)

    def _check(self, i):
        i = int(i)
        if not 0 <= i < self.n_rfe:
            raise IndexError(f"RFE index {i} outside 0..{self.n_rfe - 1}")
        return i

    def centreline_point(self, s):
        """Undeformed centreline point at arclength s (0 <= s <= length)."""
        s = float(np.clip(s, 0.0, self.length))
        k = min(int(np.searchsorted(self.vertex_arclength, s, side="right")) - 1,
                len(self.segment_lengths) - 1)
        return self.points[k] + (s - self.vertex_arclength[k]) * self.segment_axes[k][:, 0]

    def arclength(self, point):
        """Arclength of the centreline point nearest to ``point`` (and that distance)."""
        p = np.asarray(point, float)
        best = (np.inf, 0.0)
        for k, ell in enumerate(self.segment_lengths):
            e1 = self.segment_axes[k][:, 0]
            t = float(np.clip((p - self.points[k]) @ e1, 0.0, ell))
            dist = np.linalg.norm(p - self.points[k] - t * e1)
            if dist < best[0] - 1e-12:
                best = (dist, self.vertex_arclength[k] + t)
        return best[1], best[0]

    def rfe_containing(self, where):
        """Index of the RFE holding a centreline point, given by arclength (float) or by a
        3-D point (projected on the centreline). A point exactly at SDE j belongs to RFE j."""
        s = float(where) if np.ndim(where) == 0 else self.arclength(where)[0]
        return int(np.searchsorted(self.sde_arclength, s, side="left"))

    def vertex_rfe(self, k):
        """RFE holding polyline point k (0 -> RFE 0, last -> RFE n_SDE, corners -> L-shaped RFE)."""
        return self.rfe_containing(self.vertex_arclength[k])

    def point_matrix(self, rfe_index, r):
        """P (3 x n_q): displacement of material point r rigidly attached to RFE i is P q,
        u_i + phi_i x (r - o_i) (10.17). r may lie anywhere (e.g. an offset lug)."""
        i = self._check(rfe_index)
        P = np.zeros((3, self.n_q))
        P[:, 6 * i:6 * i + 3] = np.eye(3)
        P[:, 6 * i + 3:6 * i + 6] = -skew(np.asarray(r, float) - self.centres[i])
        return P

    def rotation_rows(self, rfe_index):
        """(3 x n_q): the small rotation vector phi_i of RFE i is rotation_rows(i) q."""
        i = self._check(rfe_index)
        Rr = np.zeros((3, self.n_q))
        Rr[:, 6 * i + 3:6 * i + 6] = np.eye(3)
        return Rr

    def force_vector(self, rfe_index, r, F):
        """Generalised force P^T F of a point force F (3-vector) applied at point r of RFE i."""
        return self.point_matrix(rfe_index, r).T @ np.asarray(F, float)

    def moment_vector(self, rfe_index, moment):
        """Generalised force of a couple (3-vector) acting on RFE i."""
        return self.rotation_rows(rfe_index).T @ np.asarray(moment, float)

    # ---- constraints D^T q = 0 ----------------------------------------------------------------
    def clamp(self, rfe_index, point):
        """6 rows D^T: displacement of ``point`` of RFE i and its rotation are zero."""
        return np.vstack([self.point_matrix(rfe_index, point), self.rotation_rows(rfe_index)])

    def pin(self, rfe_index, point):
        """3 rows D^T: displacement of ``point`` of RFE i is zero (spherical joint)."""
        return self.point_matrix(rfe_index, point)

    def hinge(self, rfe_index, point, axis):
        """5 rows D^T: ``point`` fixed, rotation free only about ``axis`` (revolute joint)."""
        axes = section_axes(axis, np.roll(np.asarray(axis, float), 1))
        return np.vstack([self.point_matrix(rfe_index, point),
                          axes[:, 1:].T @ self.rotation_rows(rfe_index)])

    def constraint_rows(self, constraints):
        """Stack None / one D^T array / a list of them into D^T (m x n_q)."""
        if constraints is None:
            return np.zeros((0, self.n_q))
        if isinstance(constraints, np.ndarray):
            return np.atleast_2d(constraints)
        return np.vstack([np.atleast_2d(c) for c in constraints])

    @staticmethod
    def kkt_matrix(X, Dt):
        """[[X, -D], [D^T, 0]] of (10.5), X = M (dynamics) or K (statics), D = Dt.T."""
        m = Dt.shape[0]
        return np.block([[X, -Dt.T], [Dt, np.zeros((m, m))]])

    def static_deflection(self, F, constraints):
        """Solve K q - D R = F, D^T q = 0. Returns (q, R); R are the constraint reactions
        acting on the beam (for a clamp: force then moment at the clamped point, global)."""
        Dt = self.constraint_rows(constraints)
        rhs = np.concatenate([np.asarray(F, float), np.zeros(Dt.shape[0])])
        x = np.linalg.solve(self.kkt_matrix(self.stiffness_matrix, Dt), rhs)
        return x[:self.n_q], x[self.n_q:]

    def _n_rigid(self, constraints):
        """Number of rigid-body motions the constraints leave free."""
        Dt = self.constraint_rows(constraints)
        if Dt.shape[0] == 0:
            return 6
        return 6 - np.linalg.matrix_rank(Dt @ self.rigid_body_modes())

    def natural_frequencies(self, constraints=None, k=None):
        """Undamped natural frequencies omega (rad/s, ascending) and mode shapes (n_q x k,
        M-normalised, satisfying the constraints): null-space reduction q = N y with
        D^T N = 0, then K_r y = omega^2 M_r y. Rigid-body modes appear as omega ~ 0."""
        Dt = self.constraint_rows(constraints)
        N = scipy.linalg.null_space(Dt) if Dt.shape[0] else np.eye(self.n_q)
        Kr = N.T @ self.stiffness_matrix @ N
        Mr = N.T @ self.mass_matrix @ N
        hi = Kr.shape[0] if k is None else min(int(k), Kr.shape[0])
        w2, Y = scipy.linalg.eigh(0.5 * (Kr + Kr.T), 0.5 * (Mr + Mr.T), subset_by_index=(0, hi - 1))
        return np.sqrt(np.clip(w2, 0.0, None)), N @ Y
