"""RFEM beam layer (offshore_ocp.rfem): section constants, division, mass, stiffness,
statics and natural frequencies against Euler-Bernoulli closed forms, a portal frame
against an independent 3-D frame stiffness method, gravity / base inertia, damping.

Reference: steel box 0.8 m x 0.8 m, 20 mm wall, E = 2.1e11 Pa, G = 8.1e10 Pa, 7850 kg/m^3;
cantilever L = 10 m along x, clamped at its first point (RFE 0, the half-piece RFE).

Tolerances. The RFEM errors measured here are O(1/n^2) (midpoint-rule lumping of the
flexibility; e.g. the tip-load deflection is exactly PL^3/(3EI) (1 - 1/(4 n^2))), so at
n = 20 they are ~1e-3 and the required 1 % leaves a factor ~4-10 of margin. "Rigid" shear
(kappa = 1e4) adds a relative shear flexibility 3EI/(kappa G A L^2) ~ 1e-6, far below
every tolerance. Quantities that are exact in the RFEM (axial static stretch, mass,
resultants) are checked at 1e-9 (round-off with condition numbers ~1e8).
Run `python tests/core/test_rfem_beam.py` to print the error tables.
"""
import numpy as np
import pytest
import scipy.linalg

from offshore_ocp.rfem import GRAVITY, BoxSection, GenericSection, Material, RfeChain

SEC = BoxSection(0.8, 0.8, 0.02)
MAT = Material(E=2.1e11, G=8.1e10, density=7850.0, damping_ratio=0.01)
L = 10.0
TIP = np.array([L, 0.0, 0.0])
NS = (5, 10, 20, 40)
BETA_L = np.array([1.87510407, 4.69409113, 7.85475744, 10.99554073])   # roots of cos cosh = -1
EPS = np.finfo(float).eps


def cantilever(n, **kw):
    chain = RfeChain([[0, 0, 0], TIP], SEC, MAT, n, **kw)
    return chain, chain.clamp(0, [0.0, 0.0, 0.0])          # RFE 0 clamped at its start


def tip_displacement(chain, q):
    return chain.point_matrix(chain.vertex_rfe(1), TIP) @ q


def assert_converges(errors, ns=NS, at20=0.01, order=1.5):
    """|error| falls monotonically with n, is < at20 at n = 20, observed order > ``order``."""
    e = np.abs(np.asarray(errors))
    assert np.all(e[1:] < e[:-1]), e
    assert e[list(ns).index(20)] < at20, e
    orders = np.log(e[:-1] / e[1:]) / np.log(np.asarray(ns[1:]) / np.asarray(ns[:-1]))
    assert np.all(orders > order), orders


# ---- section, division, mass -----------------------------------------------------------------
def test_box_section_constants():
    b, t = 0.8, 0.02
    assert SEC.A == pytest.approx(b * b - (b - 2 * t) ** 2, rel=1e-12)
    assert SEC.I_y == pytest.approx((b ** 4 - (b - 2 * t) ** 4) / 12, rel=1e-12)
    assert SEC.I_z == pytest.approx(SEC.I_y, rel=1e-12)
    assert SEC.J_t == pytest.approx(4 * ((b - t) ** 2) ** 2 * t / (4 * (b - t)), rel=1e-12)
    assert SEC.I_p == pytest.approx(2 * SEC.I_y, rel=1e-12)
    rect = BoxSection(width=0.8, height=0.5, wall=0.02)    # width along e2, height along e3
    assert rect.I_y == pytest.approx((0.8 * 0.5 ** 3 - 0.76 * 0.46 ** 3) / 12, rel=1e-12)
    assert rect.I_z == pytest.approx((0.5 * 0.8 ** 3 - 0.46 * 0.76 ** 3) / 12, rel=1e-12)
    with pytest.raises(ValueError):
        BoxSection(0.8, 0.8, 0.4)


PORTAL = [[0, 0, 0], [0, 0, 10], [10, 0, 10], [10, 0, 0]]


def test_division_counts_and_rfe_lookup():
    c = RfeChain(PORTAL, SEC, MAT, [4, 6, 4])
    assert (c.n_sde, c.n_rfe, c.n_q) == (14, 15, 90)
    assert [c.vertex_rfe(k) for k in range(4)] == [0, 4, 10, 14]
    assert len(c.rfe_parts[4]) == 2 and len(c.rfe_parts[0]) == 1   # corner RFE is L-shaped
    assert np.allclose(c.sde_points[0], [0, 0, 1.25]) and c.sde_lengths[4] == pytest.approx(10 / 6)
    s = c.sde_arclength[3]
    assert c.rfe_containing(s) == 3 and c.rfe_containing(s + 1e-9) == 4   # at SDE j -> RFE j
    assert c.rfe_containing([5.0, 0.3, 10.2]) == 7                # off-axis point, projected
    assert np.allclose(c.centreline_point(15.0), [5, 0, 10])


def test_mass_matrix_and_gravity():
    for pts, n in (([[0, 0, 0], TIP], 20), (PORTAL, [4, 6, 4])):
        c = RfeChain(pts, SEC, MAT, n)
        length = sum(np.linalg.norm(np.diff(pts, axis=0), axis=1))
        assert c.total_mass == pytest.approx(MAT.density * SEC.A * length, rel=1e-12)
        M = c.mass_matrix
        assert np.allclose(M, M.T, rtol=0, atol=1e-9 * np.abs(M).max())
        assert np.linalg.eigvalsh(M).min() > 0.0
        Qg = c.gravity_force()
        assert Qg[2::6].sum() == pytest.approx(-c.total_mass * GRAVITY, rel=1e-12)
        assert np.all(Qg[3::6] == 0) and np.all(Qg[0::6] == 0)
    # straight interior RFE (cantilever, n = 20): length Delta, CoM at its middle
    c = RfeChain([[0, 0, 0], TIP], SEC, MAT, 20)
    d, rho = 0.5, MAT.density
    assert np.allclose(c.centres[3], [3 * d, 0, 0])
    J = np.diag([rho * SEC.I_p * d, rho * (SEC.A * d ** 3 / 12 + SEC.I_y * d),
                 rho * (SEC.A * d ** 3 / 12 + SEC.I_z * d)])
    assert np.allclose(c.inertias[3], J, rtol=1e-12, atol=0)
    # corner RFE of the portal: CoM inside the corner, full inertia tensor (J_xz != 0)
    c = RfeChain(PORTAL, SEC, MAT, 10)
    i = c.vertex_rfe(1)
    assert np.allclose(c.centres[i], [0.125, 0, 9.875])
    assert abs(c.inertias[i][0, 2]) > 1e-3 * c.inertias[i][0, 0]


def test_stiffness_symmetric_psd_six_rigid_modes():
    for pts in ([[0, 0, 0], TIP], PORTAL):
        for sf in (None, 0.44):
            c = RfeChain(pts, SEC, MAT, 10, shear_factor=sf)
            K = c.stiffness_matrix
            assert np.array_equal(K, K.T)
            assert np.abs(K @ c.rigid_body_modes()).max() < 1e-12 * np.abs(K).max()
            s = 1 / np.sqrt(np.diag(K))                   # Jacobi scaling: mixed N/m, N m/rad
            K_scaled = K * s[:, None] * s[None, :]
            ev = np.linalg.eigvalsh(K_scaled)
            # 6 round-off zeros (measured ~1e-15) within eigvalsh's bound n_q eps ||K_scaled||
            # (<= 1.3e-13), then the 7th eigenvalue over 1e3 times that bound (5e-9 for the
            # portal with rigid shear, the worst case here)
            zero = c.n_q * EPS * np.linalg.norm(K_scaled, 2)
            assert np.all(np.abs(ev[:6]) < zero) and ev[6] > 1e3 * zero


# ---- cantilever statics ---------------------------------------------------------------------
def static_errors():
    P, EI, EA = 1.0e5, MAT.E * SEC.I_y, MAT.E * SEC.A
    q_line = MAT.density * SEC.A * GRAVITY
    rows = []
    for n in NS:
        c, D = cantilever(n)
        tip = c.vertex_rfe(1)
        w_p = tip_displacement(c, c.static_deflection(c.force_vector(tip, TIP, [0, 0, -P]), D)[0])[2]
        w_g = tip_displacement(c, c.static_deflection(c.gravity_force(), D)[0])[2]
        u_a = tip_displacement(c, c.static_deflection(c.force_vector(tip, TIP, [P, 0, 0]), D)[0])[0]
        rows.append((n, -w_p / (P * L ** 3 / (3 * EI)) - 1, -w_g / (q_line * L ** 4 / (8 * EI)) - 1,
                     u_a / (P * L / EA) - 1))
    return np.array(rows)


def test_cantilever_statics_converge():
    err = static_errors()
    assert_converges(err[:, 1])                                  # tip load, PL^3/(3EI)
    assert_converges(err[:, 2])                                  # self-weight, qL^4/(8EI)
    # tip load: midpoint rule on a quadratic -> exactly -1/(4 n^2) (+1e-6 shear, kappa 1e4)
    assert np.allclose(err[:, 1], -1 / (4 * err[:, 0] ** 2), atol=2e-6)
    # axial: every SDE carries the same N, so the RFEM stretch is exact for any n
    assert np.all(np.abs(err[:, 3]) < 1e-9)


def test_clamp_reactions_and_point_operators():
    c, D = cantilever(10)
    P = 1.0e5
    q, R = c.static_deflection(c.force_vector(c.vertex_rfe(1), TIP, [0, 0, -P]), D)
    assert np.allclose(R, [0, 0, P, 0, -P * L, 0], atol=1e-6 * P * L)   # support on the beam
    # SDE section loads [N, V_2, V_3, M_t, M_2, M_3] (after-part on before-part, axes x, y, z):
    # statically determinate, so exact: V_3 = -P, M_2 = P (L - s) at every SDE
    s = c.sde_arclength
    loads = c.sde_loads(q)
    assert np.allclose(loads[:, 2], -P) and np.allclose(loads[:, 4], P * (L - s))
    assert np.allclose(loads[:, [0, 1, 3, 5]], 0, atol=1e-6 * P)
    # self-weight lumped at the RFE centres of mass keeps the exact moment q (L - s)^2 / 2
    loads = c.sde_loads(c.static_deflection(c.gravity_force(), D)[0])
    assert np.allclose(loads[:, 4], MAT.density * SEC.A * GRAVITY * (L - s) ** 2 / 2, rtol=1e-9)
    a, w, r = np.array([0.1, -0.2, 0.3]), np.array([1e-3, 2e-3, -3e-3]), np.array([4.1, 0.7, -0.4])
    q_rigid = c.rigid_body_modes() @ np.concatenate([a, w])
    for i in (0, 4, c.n_rfe - 1):                       # any point rigidly attached to any RFE
        assert np.allclose(c.point_matrix(i, r) @ q_rigid, a + np.cross(w, r), atol=1e-14)
        assert np.allclose(c.rotation_rows(i) @ q_rigid, w, atol=1e-15)
    F = np.array([3.0, -1.0, 2.0])                      # virtual work of a point force
    assert c.force_vector(4, r, F) @ q_rigid == pytest.approx(F @ (a + np.cross(w, r)), rel=1e-12)
    # dynamic KKT (10.5) at rest under gravity: clamped RFE 0 does not accelerate and the
    # clamp carries its weight; every other RFE falls freely at g
    Dt = D
    x = np.linalg.solve(c.kkt_matrix(c.mass_matrix, Dt),
                        np.concatenate([c.gravity_force(), np.zeros(6)]))
    acc, R = x[:c.n_q], x[c.n_q:]
    assert np.allclose(Dt @ acc, 0, atol=1e-12) and np.allclose(acc[8::6], -GRAVITY)
    assert R[2] == pytest.approx(c.masses[0] * GRAVITY, rel=1e-12)


# ---- cantilever natural frequencies ---------------------------------------------------------
# beam along x: DOF types per RFE are [x, y, z, phi, theta, psi]
GROUPS = {"axial": (0,), "bend_xy": (1, 5), "bend_xz": (2, 4), "torsion": (3,)}


def exact_frequencies(modes=3):
    """Euler-Bernoulli cantilever omega (rad/s) of the first ``modes`` modes of each type."""
    E, G, rho = MAT.E, MAT.G, MAT.density
    odd = (2 * np.arange(1, modes + 1) - 1) * np.pi / (2 * L)
    return {"bend_xy": BETA_L[:modes] ** 2 * np.sqrt(E * SEC.I_z / (rho * SEC.A * L ** 4)),
            "bend_xz": BETA_L[:modes] ** 2 * np.sqrt(E * SEC.I_y / (rho * SEC.A * L ** 4)),
            "torsion": odd * np.sqrt(G * SEC.J_t / (rho * SEC.I_p)),
            "axial": odd * np.sqrt(E / rho)}


def roundoff_eigenvalue(chain):
    """eps ||K|| ||M^-1||: the round-off scale of a computed omega^2. The Cholesky-reduced
    problem L^-1 K L^-T (M = L L^T) has norm <= ||K|| ||M^-1||, and a backward-stable
    eigensolver returns its eigenvalues to a small multiple (<= n_q) of eps times that norm;
    the constraint null-space reduction only lowers ||K|| and raises the smallest M eigenvalue."""
    M = chain.mass_matrix
    return EPS * np.linalg.norm(chain.stiffness_matrix, 2) / np.linalg.eigvalsh(M)[0]


def group_content(chain, modes):
    """C_g = V^T M_g V per DOF group g for M-orthonormal modes V. M is diagonal on a straight
    beam along x, so M_g (M restricted to the group's DOFs) is the M-orthogonal projector
    onto them and the eigenvalues of C_g are cos^2 of the principal angles between span V
    and the group's DOFs. They are 0 or 1 exactly when span V is spanned by pure modes,
    whichever basis the eigensolver picked inside a degenerate eigenspace."""
    M = chain.mass_matrix
    masks = {g: np.isin(np.arange(chain.n_q) % 6, idx) for g, idx in GROUPS.items()}
    return {g: modes.T @ (M * np.outer(m, m)) @ modes for g, m in masks.items()}


def classify_modes(chain, omega, modes, purity=1e-3):
    """Frequencies per motion type: Ritz values of diag(omega^2) on the part of span V that
    lies in each DOF group. Asserts span V splits into the groups (cos^2 within ``purity``
    of 0 or 1). ``omega`` must end below a gap, so that no degenerate pair (the square box
    bends alike in both planes) is cut in half; the whole eigenspace is then in span V.

    ``purity``: round-off tilts a computed eigenvector by theta <= n_q roundoff_eigenvalue / gap
    (Davis-Kahan), < 1e-2 here (n = 40: 250 x 2.2 rad^2/s^2 over the 5.9e4 rad^2/s^2 between
    bending 2 and torsion 1), and cos^2 of a principal angle moves by theta^2 < 1e-4. A tilt of
    the bending planes by alpha moves it by sin^2(alpha)."""
    out = {}
    for g, C in group_content(chain, modes).items():
        cos2, U = np.linalg.eigh(C)
        assert np.all(np.minimum(cos2, 1 - cos2) < purity), (g, cos2)
        Ug = U[:, cos2 > 0.5]
        out[g] = np.sqrt(np.linalg.eigvalsh(Ug.T @ (omega[:, None] ** 2 * Ug)))
    return out


def frequency_errors(rotary_inertia=False):
    exact = exact_frequencies(4)
    # cut between bending modes 3 and 4 (torsion 2, axial 2 lie on either side: single modes)
    cut = np.sqrt(exact["bend_xy"][2] * exact["bend_xy"][3])
    rows = []
    for n in NS:
        c, D = cantilever(n, rotary_inertia=rotary_inertia)
        omega, modes = c.natural_frequencies(D, k=16)
        assert omega[-1] > cut                        # every mode below the cut computed
        below = omega < cut
        found = classify_modes(c, omega[below], modes[:, below])
        assert {g: len(f) for g, f in found.items()} == {"axial": 1, "bend_xy": 3, "bend_xz": 3, "torsion": 2}
        rows.append([n] + [found[g][m] / exact[g][m] - 1 for g in ("bend_xy", "bend_xz")
                           for m in range(3)]
                    + [found["torsion"][0] / exact["torsion"][0] - 1, found["axial"][0] / exact["axial"][0] - 1])
    return np.array(rows)


def test_cantilever_frequencies_converge():
    # Euler-Bernoulli mass distribution (no section rotary inertia about e2, e3), rigid shear
    err = frequency_errors(rotary_inertia=False)
    for col in range(1, err.shape[1]):                # 3 bending x 2 planes, torsion, axial
        assert_converges(err[:, col])


def test_rotary_inertia_lowers_bending_frequencies():
    # Rayleigh beam: omega ~ omega_EB (1 - (beta r)^2 / 2); r^2 = I/A = 0.10 m^2 here, so
    # about -0.2 %, -1.2 %, -3.4 % for modes 1-3: shows why the EB check drops it
    err = frequency_errors(rotary_inertia=True)[-1]   # n = 40
    assert -0.004 < err[1] < 0 and -0.02 < err[2] < -0.008 and -0.05 < err[3] < -0.025
    assert abs(err[7]) < 1e-3 and abs(err[8]) < 1e-3   # torsion, axial unchanged


def test_simply_supported_with_pins():
    c = RfeChain([[0, 0, 0], TIP], SEC, MAT, 20, rotary_inertia=False)
    last = c.vertex_rfe(1)
    cons = [c.pin(0, [0, 0, 0]), c.rotation_rows(0)[:1], c.pin(last, TIP)[1:]]  # roller at tip
    omega, _ = c.natural_frequencies(cons, k=1)
    exact = np.pi ** 2 * np.sqrt(MAT.E * SEC.I_y / (MAT.density * SEC.A * L ** 4))
    assert omega[0] == pytest.approx(exact, rel=0.01)
    h = c.hinge(0, [0, 0, 0], [0, 1, 0])               # hinge about y: one rigid mode left
    omega, modes = c.natural_frequencies(h, k=2)
    # omega_0^2 is a round-off zero, well below the first elastic omega^2 (bending in x-y,
    # where the hinge acts as a clamp): bound 18 rad^2/s^2 against 3.4e3 rad^2/s^2; measured
    # 2e-5 to 5e-4 rad^2/s^2 depending on the OpenBLAS kernel
    lam_zero = c.n_q * roundoff_eigenvalue(c)
    assert omega[0] ** 2 < lam_zero < 0.01 * omega[1] ** 2
    # its shape is the rigid rotation about the hinge axis, up to the Davis-Kahan tilt
    # lam_zero / gap; angles measured in the M inner product (kinetic energy)
    L_m = np.linalg.cholesky(c.mass_matrix)
    rotation_y = c.rigid_body_modes() @ [0, 0, 0, 0, 1, 0]
    tilt = scipy.linalg.subspace_angles(L_m.T @ rotation_y[:, None], L_m.T @ modes[:, :1])[0]
    assert np.sin(tilt) < lam_zero / (omega[1] ** 2 - lam_zero)
    # the hinge point stays put (the modes are built in the constraints' null space)
    hinge_motion = c.point_matrix(0, [0, 0, 0]) @ modes[:, 0]
    assert np.abs(hinge_motion).max() < c.n_q * EPS * np.abs(modes[:, 0]).max()


# ---- portal frame against a 3-D Euler-Bernoulli frame stiffness method ------------------------
def frame_stiffness_method(nodes, elements, sec, mat, up, fixed, load_node, load):
    """Direct stiffness method, 12x12 Euler-Bernoulli frame elements (exact for nodal loads)."""
    nodes = np.asarray(nodes, float)
    K = np.zeros((6 * len(nodes), 6 * len(nodes)))

    def bending(EI, ell, s):    # (w1, th1, w2, th2) with th = s dw/dx
        k = EI / ell ** 3 * np.array([[12, 6 * ell, -12, 6 * ell], [6 * ell, 4 * ell ** 2, -6 * ell, 2 * ell ** 2],
                                      [-12, -6 * ell, 12, -6 * ell], [6 * ell, 2 * ell ** 2, -6 * ell, 4 * ell ** 2]])
        t = np.diag([1, s, 1, s])
        return t @ k @ t

    for a, b in elements:
        d = nodes[b] - nodes[a]
        ell = np.linalg.norm(d)
        e1 = d / ell
        e3 = np.asarray(up, float) - (np.asarray(up, float) @ e1) * e1
        e3 /= np.linalg.norm(e3)
        T3 = np.array([e1, np.cross(e3, e1), e3])       # rows: local axes
        kl = np.zeros((12, 12))
        for idx, kk in (((0, 6), mat.E * sec.A / ell * np.array([[1, -1], [-1, 1]])),
                        ((3, 9), mat.G * sec.J_t / ell * np.array([[1, -1], [-1, 1]])),
                        ((1, 5, 7, 11), bending(mat.E * sec.I_z, ell, 1.0)),
                        ((2, 4, 8, 10), bending(mat.E * sec.I_y, ell, -1.0))):
            kl[np.ix_(idx, idx)] += kk
        T = np.kron(np.eye(4), T3)
        dofs = np.r_[6 * a:6 * a + 6, 6 * b:6 * b + 6]
        K[np.ix_(dofs, dofs)] += T.T @ kl @ T
    free = np.setdiff1d(np.arange(K.shape[0]), [6 * f + j for f in fixed for j in range(6)])
    F = np.zeros(K.shape[0])
    F[6 * load_node:6 * load_node + 3] = load
    u = np.zeros(K.shape[0])
    u[free] = np.linalg.solve(K[np.ix_(free, free)], F[free])
    return u.reshape(-1, 6)[load_node, :3]


RECT = BoxSection(width=0.8, height=0.5, wall=0.02)   # unequal planes test the section axes
UP = (0.0, 1.0, 0.0)                                   # e3 normal to the frame plane
LOADS = {"sway_in_plane": (1, [1.0e5, 0, 0]), "sway_out_of_plane": (1, [0, 1.0e5, 0]),
         "top_middle_vertical": (4, [0, 0, -1.0e5])}
NODES = PORTAL + [[5, 0, 10]]


def portal_rfem(n, load_node, load):
    c = RfeChain(PORTAL, RECT, MAT, n, up=UP)
    cons = [c.clamp(0, PORTAL[0]), c.clamp(c.vertex_rfe(3), PORTAL[3])]
    i = c.rfe_containing(NODES[load_node])
    q, _ = c.static_deflection(c.force_vector(i, NODES[load_node], load), cons)
    return c.point_matrix(i, NODES[load_node]) @ q


def portal_errors():
    rows = {}
    for name, (node, load) in LOADS.items():
        ref = frame_stiffness_method(NODES, [(0, 1), (1, 4), (4, 2), (2, 3)], RECT, MAT, UP,
                                     fixed=(0, 3), load_node=node, load=load)
        comp = int(np.argmax(np.abs(load)))
        vals = np.array([portal_rfem(n, node, load)[comp] for n in NS])
        rows[name] = (vals / ref[comp] - 1, ref[comp], vals)
    return rows


def test_frame_stiffness_method_matches_closed_form_portal():
    # fixed-base portal, rigid joints, inextensible members: K = 24 E I_c/h^3 (6k+1)/(6k+4),
    # k = (I_b/b)/(I_c/h) (two fixed-fixed columns for k -> inf, two cantilevers for k -> 0)
    stiff = BoxSection(0.8, 0.5, 0.02)
    big_EA = GenericSection(A=1e6 * stiff.A, I_y=stiff.I_y, I_z=stiff.I_z, J_t=stiff.J_t)
    u = frame_stiffness_method(NODES, [(0, 1), (1, 4), (4, 2), (2, 3)], big_EA, MAT, UP,
                               fixed=(0, 3), load_node=1, load=[1.0e5, 0, 0])
    EI, k = MAT.E * stiff.I_z, 1.0
    assert u[0] == pytest.approx(1.0e5 * 10 ** 3 / (24 * EI) * (6 * k + 4) / (6 * k + 1), rel=1e-6)


def test_portal_frame_rfem_matches_stiffness_method():
    for name, (err, ref, vals) in portal_errors().items():
        if name == "top_middle_vertical":
            # n = 5 is odd: an SDE sits exactly at the loaded top-beam middle (the load then
            # goes to the RFE before it), so the error changes sign there; even n from 10 on
            assert_converges(err[1:], ns=NS[1:])
        else:
            assert_converges(err)
        # Richardson extrapolation of n = 20, 40 (O(1/n^2)) lands much closer still
        rich = (4 * vals[-1] - vals[-2]) / 3
        assert rich / ref - 1 == pytest.approx(0, abs=1e-4), (name, rich / ref - 1)


# ---- base inertia, damping ---------------------------------------------------------------------
def test_base_inertia_force_is_gravity_of_minus_a():
    c = RfeChain(PORTAL, SEC, MAT, 5)
    assert np.allclose(c.base_inertia_force([0, 0, GRAVITY]), c.gravity_force(), rtol=1e-12, atol=0)
    a = np.array([0.3, -1.2, 0.5])
    Q = c.base_inertia_force(a)
    assert np.allclose(c.rigid_translation().T @ Q, -c.total_mass * a, rtol=1e-12)
    assert np.allclose(Q.reshape(-1, 6)[:, 3:], 0, atol=1e-9)   # o_i = CoM: no moments


def test_stiffness_proportional_damping():
    c, D = cantilever(10)
    omega, modes = c.natural_frequencies(D, k=4)
    Lf = c.damping_matrix(D)                     # default: material ratio at omega_1
    zeta = np.einsum("im,ij,jm->m", modes, Lf, modes) / (2 * omega)
    assert np.allclose(zeta[:2], MAT.damping_ratio, rtol=1e-9)
    assert np.allclose(zeta[2:], MAT.damping_ratio * omega[2:] / omega[0], rtol=1e-9)
    beta = c.set_rayleigh_damping(omega[2], 0.05)
    assert beta == pytest.approx(0.1 / omega[2])
    zeta = np.einsum("im,ij,jm->m", modes, c.damping_matrix(), modes) / (2 * omega)
    assert zeta[2] == pytest.approx(0.05, rel=1e-9)
    free = RfeChain([[0, 0, 0], TIP], SEC, MAT, 10)   # free-free: 6 rigid modes, undamped
    w_free, m_free = free.natural_frequencies(k=7)
    z = np.einsum("im,ij,jm->m", m_free, free.damping_matrix(), m_free) / (2 * w_free[6])
    assert z[6] == pytest.approx(MAT.damping_ratio, rel=1e-9)


if __name__ == "__main__":
    np.set_printoptions(precision=3, suppress=False, linewidth=150)
    print("statics: n, tip-load, self-weight, axial relative errors\n", static_errors())
    print("frequencies (EB): n, bend_xy 1-3, bend_xz 1-3, torsion, axial\n", frequency_errors())
    print("frequencies (with rotary inertia)\n", frequency_errors(True))
    for name, (err, ref, vals) in portal_errors().items():
        print(name, f"ref {ref:.6e}", "errors", err, f"richardson {(4 * vals[-1] - vals[-2]) / 3 / ref - 1:.2e}")
