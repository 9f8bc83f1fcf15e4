"""Full A-frame by the rigid finite element method, eqs. (10.29)-(10.36).

The frame is one beam (Fig. 10.4): hinge A_L -> left leg top -> right leg top -> hinge
A_R, divided into RFEs and SDEs (``rfem/beam.py``), expressed in the deck frame {D} that
moves with T_D(t) (10.41). It is held by spherical hinges at A_L, A_R (3 reactions each)
and two servomotors S_L, S_R of fixed length (the frame angle is held constant, one axial
force each): the constraint vector R = [S_R, S_L, R_AR, R_AL] of (10.35), 8 reactions.
The rope runs from the deck-fixed drum H over the pulley S at the middle of the top beam
to the load L (a particle, inertial coordinates); its stretch and tension are those of
the simplified model, (10.31)-(10.32), but the pulley moves with the flexible frame.
Generalised coordinates q = [q_F, x_L, y_L, z_L] (the drum angle is kinematic), so
n_q = 6(1 + n) + 3 plus the driven drum angle: the document's 6(1+n) + 4.

Moving base (the e_i of (10.21)), linearised about the undeformed frame: in deck axes
each RFE feels gravity R^T g and the d'Alembert force of the deck's motion at its centre
of mass, -m (R^T p'' + alpha x c + omega x (omega x c)), and the couple -J alpha
(gyroscopic and Coriolis terms of the small elastic motion are neglected).

Equations (10.34) M q'' + L q' + K q = Q + D R with D^T q = 0 in the acceleration form
(10.36), integrated by the constrained Newmark rule of ``rfem/newmark.py`` (implicit, so
the frame's stiff modes do not limit the step).
"""
from dataclasses import dataclass

import numpy as np

from ...rfem.beam import RfeChain
from ...rfem.deck import deck_kinematics
from ...rfem.newmark import ConstrainedNewmark
from ...rfem.section import BoxSection, Material

GRAVITY = 9.81
SHEAR_FACTOR_BOX = 0.44     # Timoshenko shear coefficient of a square box (about A_web / A)


@dataclass(frozen=True)
class FrameGeometry:
    hinge_left: tuple
    hinge_right: tuple
    leg_top_left: tuple
    leg_top_right: tuple
    servo_deck_left: tuple
    servo_deck_right: tuple
    servo_leg_left: tuple
    servo_leg_right: tuple


class FullAFrame:
    """RFEM A-frame + rope + load on a moving deck (numeric)."""

    def __init__(self, geometry: FrameGeometry, section: BoxSection, material: Material,
                 elements_per_beam, rope, drum_centre, drum_radius, load_mass, load_start,
                 pulley):
        g = geometry
        points = [g.hinge_left, g.leg_top_left, g.leg_top_right, g.hinge_right]
        legdir = np.subtract(g.leg_top_left, g.hinge_left)
        beamdir = np.subtract(g.leg_top_right, g.leg_top_left)
        normal = np.cross(beamdir, legdir)              # e3 normal to the frame's plane
        self.chain = RfeChain(points, section, material, elements_per_beam, up=normal,
                              shear_factor=SHEAR_FACTOR_BOX)
        c = self.chain
        self.geometry = g
        self.n_frame = c.n_q
        self.n = c.n_q + 3
        self.pulley0 = np.asarray(pulley, dtype=float)
        self.pulley_rfe = c.rfe_containing(self.pulley0)
        self.P_pulley = c.point_matrix(self.pulley_rfe, self.pulley0)
        self._pulley_dofs = c.dofs(self.pulley_rfe)
        self._P6 = self.P_pulley[:, self._pulley_dofs]
        self.drum_centre = np.asarray(drum_centre, dtype=float)
        self.drum_radius = float(drum_radius)
        self.rope_EA, self.rope_damping = float(rope[0]), float(rope[1])
        self.load_mass = float(load_mass)
        self.load_start = np.asarray(load_start, dtype=float)

        # constraints (10.35): R = [S_R, S_L, R_AR (3), R_AL (3)]
        rows, self.servo_axes = [], []
        for deck_pt, leg_pt in ((g.servo_deck_right, g.servo_leg_right),
                                (g.servo_deck_left, g.servo_leg_left)):
            s, dist = c.arclength(leg_pt)
            if dist > 1e-6:
                raise ValueError(f"servomotor end {leg_pt} is not on a leg (off by {dist:.3g} m)")
            axis = np.subtract(leg_pt, deck_pt) / np.linalg.norm(np.subtract(leg_pt, deck_pt))
            self.servo_axes.append(axis)
            rows.append(axis @ c.point_matrix(c.rfe_containing(s), leg_pt))
        rows.append(c.pin(c.n_rfe - 1, g.hinge_right))
        rows.append(c.pin(0, g.hinge_left))
        Dt_frame = c.constraint_rows(rows)
        self.Dt = np.hstack([Dt_frame, np.zeros((Dt_frame.shape[0], 3))])
        self.reaction_names = ["S_R", "S_L", "R_AR_x", "R_AR_y", "R_AR_z", "R_AL_x", "R_AL_y", "R_AL_z"]

        n = self.n
        self.M = np.zeros((n, n))
        self.M[: c.n_q, : c.n_q] = c.mass_matrix
        self.M[c.n_q:, c.n_q:] = self.load_mass * np.eye(3)
        self.K = np.zeros((n, n))
        self.K[: c.n_q, : c.n_q] = c.stiffness_matrix
        self.C = np.zeros((n, n))
        self.C[: c.n_q, : c.n_q] = c.damping_matrix(Dt_frame)
        self._rfe_mass = c.masses
        self._rfe_centres = c.centres
        self._rfe_inertia = c.inertias

        # static equilibrium with the load hanging at its start, and l_0 from it
        self.q_static, self.R_static = self._static_state()
        S = self.pulley0 + self.P_pulley @ self.q_static[: c.n_q]
        self.geometric_length = (np.linalg.norm(S - self.drum_centre)
                                 + np.linalg.norm(S - self.load_start))
        self.unstretched_length = self.geometric_length / (
            1.0 + self.load_mass * GRAVITY / self.rope_EA)

    # ---- forces ---------------------------------------------------------------------
    def frame_body_forces(self, R, a_origin, omega, alpha):
        """Gravity and moving-base forces on the frame in deck axes (linearised), one row per
        time: R (n, 3, 3), a_origin (n, 3) inertial, omega and alpha (n, 3) in deck axes."""
        R, a_origin = np.atleast_3d(R).reshape(-1, 3, 3), np.atleast_2d(a_origin)
        omega, alpha = np.atleast_2d(omega), np.atleast_2d(alpha)
        n_t, c = R.shape[0], self._rfe_centres                       # (n_rfe, 3)
        g_deck = np.einsum("nji,j->ni", R, np.array([0.0, 0.0, -GRAVITY]))
        a_deck = np.einsum("nji,nj->ni", R, a_origin)
        acc = (a_deck[:, None, :] + np.cross(alpha[:, None, :], c[None])
               + np.cross(omega[:, None, :], np.cross(omega[:, None, :], c[None])))
        f = np.zeros((n_t, self.chain.n_rfe, 6))
        f[:, :, :3] = self._rfe_mass[None, :, None] * (g_deck[:, None, :] - acc)
        f[:, :, 3:] = -np.einsum("rij,nj->nri", self._rfe_inertia, alpha)
        return f.reshape(n_t, -1)

    def rope(self, q, v, deck, k, drum_angle, drum_speed):
        """Tension (raw, before the slack switch), unit vectors and pulley position at step k."""
        R, p, pv, om = deck["R"][k], deck["p"][k], deck["v"][k], deck["omega"][k]
        dofs = self._pulley_dofs
        s_deck = self.pulley0 + self._P6 @ q[dofs]
        S = p + R @ s_deck
        S_vel = pv + R @ (np.cross(om, s_deck) + self._P6 @ v[dofs])
        H = p + R @ self.drum_centre
        H_vel = pv + R @ np.cross(om, self.drum_centre)
        nF = self.n_frame
        up, down = S - H, S - q[nF:]
        lu, ld = np.sqrt(up @ up), np.sqrt(down @ down)
        eu, ed = up / lu, down / ld
        r = self.drum_radius
        stretch = lu + ld - self.unstretched_length + r * drum_angle
        rate = eu @ (S_vel - H_vel) + ed @ (S_vel - v[nF:]) + r * drum_speed
        stiffness = self.rope_EA / (self.unstretched_length - r * drum_angle)
        return stiffness * stretch + self.rope_damping * rate, eu, ed, S, s_deck

    def rope_gradient(self):
        """d(stretch)/dq at the static state (deck at rest): the rope's line of action in q,
        used only to speed up the step's fixed-point iteration."""
        s = self.pulley0 + self.P_pulley @ self.q_static[: self.n_frame]
        eu = (s - self.drum_centre) / np.linalg.norm(s - self.drum_centre)
        ed = (s - self.load_start) / np.linalg.norm(s - self.load_start)
        b = np.zeros(self.n)
        b[: self.n_frame] = self.P_pulley.T @ (eu + ed)
        b[self.n_frame:] = -ed
        return b

    # ---- statics --------------------------------------------------------------------
    def _static_state(self):
        """Frame deflected by its weight and the rope (tension m g, straight down and to H)."""
        c = self.chain
        q = np.zeros(self.n)
        R = None
        for _ in range(3):              # the rope direction moves with the (tiny) deflection
            s = self.pulley0 + self.P_pulley @ q[: c.n_q]
            tension = self.load_mass * GRAVITY
            eu = (s - self.drum_centre) / np.linalg.norm(s - self.drum_centre)
            ed = (s - self.load_start) / np.linalg.norm(s - self.load_start)
            f = self.frame_body_forces(np.eye(3), np.zeros(3), np.zeros(3), np.zeros(3))[0]
            f += self.P_pulley.T @ (-tension * (eu + ed))
            qF, R = c.static_deflection(f, self.Dt[:, : c.n_q])
            q[: c.n_q] = qF
        q[c.n_q:] = self.load_start
        return q, R

    def reaction_forces(self, R_vec):
        """(servo forces [S_R, S_L] along their axes, hinge forces [A_R, A_L] (3 each)), deck axes."""
        return R_vec[:2], R_vec[2:5], R_vec[5:8]

    def natural_frequencies_hz(self, k=6):
        w, _ = self.chain.natural_frequencies(self.Dt[:, : self.n_frame], k=k)
        return w / (2 * np.pi)

    # ---- dynamics -------------------------------------------------------------------
    def simulate(self, motion, drum, horizon, time_step, drift_control="projection",
                 baumgarte_rate=20.0, record_every=None):
        """Replay a drum drive: drum(t) -> (angle, speed). Returns a dict of arrays."""
        n_steps = int(round(horizon / time_step))
        h = horizon / n_steps
        times = np.linspace(0.0, horizon, n_steps + 1)
        deck = deck_kinematics(motion, times)
        angles, speeds = drum(times)
        b = self.rope_gradient()
        stiffness = self.rope_EA / self.unstretched_length
        stepper = ConstrainedNewmark(self.M, self.C, self.K, self.Dt.T, h, drift_control, baumgarte_rate,
                                     force_stiffness=stiffness * np.outer(b, b),
                                     force_damping=self.rope_damping * np.outer(b, b))
        nF = self.n_frame

        body = self.frame_body_forces(deck["R"], deck["a"], deck["omega"], deck["alpha"])
        dofs, weight = self._pulley_dofs, np.array([0.0, 0.0, self.load_mass * GRAVITY])

        def force_at(k):
            def force(t, q, v):
                f = np.zeros(self.n)
                f[:nF] = body[k]
                raw, eu, ed, _, _ = self.rope(q, v, deck, k, angles[k], speeds[k])
                tension = max(0.0, raw)
                f[dofs] += self._P6.T @ (deck["R"][k].T @ (-tension * (eu + ed)))
                f[nF:] = tension * ed - weight
                return f
            return force

        q = self.q_static.copy()
        v = np.zeros(self.n)           # frame at rest on the deck, load at rest
        a, R = stepper.initial_acceleration(0.0, q, v, force_at(0))
        every = record_every or max(1, int(round(0.05 / h)))
        rec = {key: [] for key in ("t", "load_x", "load_y", "load_z", "rope_tension", "rope_tension_raw",
                                   "servo_R", "servo_L", "hinge_R", "hinge_L", "pulley_deflection",
                                   "constraint_position", "constraint_velocity", "iterations")}
        iterations = 0

        def record(k, q, v, R, it):
            raw, _, _, _, s_deck = self.rope(q, v, deck, k, angles[k], speeds[k])
            rec["t"].append(times[k])
            rec["load_x"].append(q[nF])
            rec["load_y"].append(q[nF + 1])
            rec["load_z"].append(q[nF + 2])
            rec["rope_tension"].append(max(0.0, raw))
            rec["rope_tension_raw"].append(raw)
            rec["servo_R"].append(R[0])
            rec["servo_L"].append(R[1])
            rec["hinge_R"].append(R[2:5].copy())
            rec["hinge_L"].append(R[5:8].copy())
            rec["pulley_deflection"].append(np.linalg.norm(s_deck - self.pulley0))
            rec["constraint_position"].append(np.abs(self.Dt @ q).max())
            rec["constraint_velocity"].append(np.abs(self.Dt @ v).max())
            rec["iterations"].append(it)

        record(0, q, v, R, 0)
        for k in range(1, n_steps + 1):
            q, v, a, R, it = stepper.step(times[k], q, v, a, force_at(k))
            iterations += it
            if k % every == 0 or k == n_steps:
                record(k, q, v, R, it)
        out = {key: np.asarray(val) for key, val in rec.items()}
        out["time_step_s"] = h
        out["mean_iterations"] = iterations / n_steps
        return out


def full_aframe_from_config(cfg):
    """FullAFrame for a problem file with a ``full_model:`` block."""
    fm, a = cfg.full_model, cfg.aframe
    geometry = FrameGeometry(fm.hinge_left, fm.hinge_right, fm.leg_top_left, fm.leg_top_right,
                             fm.servo_deck_left, fm.servo_deck_right, fm.servo_leg_left,
                             fm.servo_leg_right)
    section = BoxSection(fm.section.width, fm.section.height, fm.section.wall)
    material = Material(fm.material.E, fm.material.G, fm.material.density, fm.material.damping_ratio)
    return FullAFrame(geometry, section, material, fm.elements_per_beam,
                      (a.rope.EA, a.rope.damping), a.drum_centre, a.drum_radius, a.load.mass,
                      a.load.start, a.pulley)
