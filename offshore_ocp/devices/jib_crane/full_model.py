"""The jib crane's full model, ``FlexibleJibCrane`` (the document's "basic model": a flexible
jib and the auxiliary system), section 10.3.2, Table 10.1 (right column), eqs.
(10.44)-(10.48). Numeric (numpy/scipy); CasADi only derives and evaluates the Lagrangian.
Its pieces: ``full_model_kinematics.py``, ``full_model_energies.py`` (with Lagrange's
equations), ``full_model_integrator.py`` (the Newmark steps), ``full_model_outputs.py``;
this module holds the statics and the run.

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
it changes the load's path by < 1 um and eta by < 3e-5 on the optimised drive functions (the
benchmark measures it); the second jib modes (139 rad/s, omega h = 0.35) are resolved, the
stiff drive modes (~700 rad/s, near-critically damped) are not and need not be.

Use::

    crane = FlexibleJibCrane(JibCraneParameters(...), FlexibleJibParameters.from_dict(block), motion)
    out = crane.simulate(drive_functions_from_result(result), horizon=20.0)   # or drive_functions_from_table(csv)
    out["t"], out["load_x"], out["rope_tension"], out["eta"], out["error_theta"],
    out["tip_deflection_dynamic"], out["reactions"]   # (k, 6): F_x, F_y, F_z, M_x, M_y, M_z
    report, controlled, idle = verify(params, full_params, motion, trajectories)  # ocp verify
"""
import casadi as ca
import numpy as np

from ...motion import VesselMotion
from ...rfem.modal_beam import CantileverModes
from . import full_model_energies as energies
from . import full_model_kinematics as kinematics
from .full_model_integrator import integrate, newmark_functions
from .full_model_outputs import BASE_NAMES, REACTION_NAMES, output_functions, run_outputs
from .full_model_parameters import DRIVE_NAMES, FlexibleJibParameters
from .model import JibCraneParameters

__all__ = ["BASE_NAMES", "COMMANDED", "DRIVE_NAMES", "REACTION_NAMES", "FlexibleJibCrane"]

COMMANDED = ("drum", "theta", "gamma")                             # order of drive_functions(t)




class FlexibleJibCrane:
    """The full model: ``FlexibleJibCrane(params, full_params, motion).simulate(drive_functions, ...)``."""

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
        s = kinematics.symbols(self)
        kinematics.jib_kinematics(self, s)
        kinematics.element_kinematics(self, s)
        kinematics.load_and_pedestal_kinematics(self, s)
        T_jib, V_jib = energies.jib_energies(self, s)
        T_el, V_el = energies.element_energies(self, s)
        T_load, V_load = energies.load_energies(self, s)
        T_ped, V_ped = energies.pedestal_energies(self, s)
        V_elastic, c_modal = energies.jib_modal_stiffness(self, s)
        T = T_jib + T_el + T_load + energies.drum_energy(self, s) + T_ped
        V = V_jib + V_el + V_load + V_ped + V_elastic
        Qnc = ca.SX.zeros(6 + self.n)                  # non-potential forces
        energies.drive_springs(self, s, Qnc)
        Qnc -= energies.rope(self, s)
        energies.drag_and_jib_damping(self, s, Qnc, c_modal)
        s.En, s.EA_ = energies.lagrange_equations(s, T, V, Qnc)
        newmark_functions(self, s)
        output_functions(self, s, energies.energy_terms(self, s, T, V), energies.momenta(self, s))
        self._base_of_t = kinematics.deck_motion_function(self)





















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
        for it in range(30):  # noqa: B007 -- the count is read after the loop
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

    def commands(self, drive_functions, times):
        """(len(times), 10): commanded [phi, psi, alpha, gamma, theta] and their rates."""
        P = self.params
        k = len(times)
        out = np.zeros((k, 10))
        out[:, 0], out[:, 1] = P.slewing_angle, P.luffing_angle
        if drive_functions is not None:
            ang, rate = drive_functions(times)
            ang, rate = np.asarray(ang, float).reshape(k, 3), np.asarray(rate, float).reshape(k, 3)
            # drive_functions(t) order (alpha, theta, gamma) -> coordinate order (alpha, gamma, theta)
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
    def simulate(self, drive_functions=None, horizon=20.0, time_step=None, record_every=None,
                 initial=None, tol=1e-12, max_iter=15, refresh_every=20):
        """Replay drive functions on the full model.

        drive_functions(t) -> (angles, rates), arrays (len(t), 3) in the order (alpha, theta, gamma)
        (e.g. :func:`drive_functions_from_result`); None: idle (all zero). ``initial``: optional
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
        drv = self.commands(drive_functions, times)
        par = self._par()
        if initial is None:
            q, v, a = self.initial_state(base[0], drv[0])
        else:
            q, v = (np.array(x, float) for x in initial)
            A = self.mass_matrix(q, base[0])
            a = np.linalg.solve(A, -np.asarray(self._eom(q, v, np.zeros(self.n), base[0], drv[0], par)).ravel())
        every = record_every or max(1, int(round(0.025 / h)))
        rec, stats = integrate(self, base, drv, h, (q, v, a), every, tol, max_iter, refresh_every)
        idx = np.array(sorted(rec))
        Q, Vv, Aa = (np.array([rec[k][i] for k in idx]) for i in range(3))
        out = self.evaluate(Q, Vv, Aa, base[idx], drv[idx])
        out["t"] = times[idx]
        out["q"], out["v"], out["a"] = Q, Vv, Aa
        run_outputs(self, out, Q, drv[idx])
        out["stats"] = stats
        return out
