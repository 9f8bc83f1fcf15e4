"""2D lumped-mass model of a reel-lay pipeline (ramp tip -> catenary -> seabed -> anchor).

Plane ``(x, z)``: x horizontal (anchor at ``x = 0``, vessel towards +x), z up, still-water
level ``z = 0``, flat seabed at ``z = -depth``. The pipe of unstretched length ``L`` is cut
into ``N`` equal segments (``N + 1`` nodes): node 0 is the anchor (fixed), node ``N`` the ramp
tip (position and velocity prescribed), nodes ``1..N-1`` are free.

Modelling choices (groundwork, stated explicitly):

* segments: axial Kelvin-Voigt springs, stiffness ``EA / l0`` and dashpot
  ``c = 2 zeta sqrt(k m_seg)`` (``zeta`` = ``damping_ratio``); linear in tension *and*
  compression; no bending stiffness, no torsion;
* lumped mass per node: structural mass ``m_s`` (steel, plus optional coating /
  contents per metre) and added mass ``Ca * rho_w * A_outer`` applied **in the local normal
  direction only** (normal = perpendicular to the mean tangent of the two adjacent
  segments), so the node mass matrix is ``m_s I + m_a (I - t t^T)`` with closed-form inverse;
* submerged weight ``w = (m_s - rho_w A_outer) g`` per metre (whole pipe submerged; the ramp
  tip is placed at ``z <= 0``);
* Morison drag relative to still water on each half segment, normal
  ``0.5 rho Cd_n D |v_n| v_n`` and tangential ``0.5 rho Cd_t pi D |v_t| v_t`` per metre
  (``|v|`` smoothed by ``sqrt(v^2 + eps^2)``);
* seabed: soft vertical springs ``k_soil`` [N/m per m of pipe] on a smoothed penetration
  ``0.5 (d + sqrt(d^2 + e^2))`` below ``z = -depth`` plus vertical damping, and a *linear
  (viscous, Coulomb-free)* horizontal friction ``-c_fric * phi * v_x`` with a smooth contact
  indicator ``phi``; friction does not act in statics (the static lying part carries the
  constant horizontal tension to the anchor).

The equations are built symbolically in CasADi (usable later in an OCP); the static solver is
a damped Newton iteration on the free node positions started from the analytic catenary.
"""
from dataclasses import dataclass, field

import casadi as ca
import numpy as np
from scipy.optimize import brentq

from ...models.model import Model

G = 9.81


@dataclass(frozen=True)
class PipeProperties:
    """Steel pipe, default 12.75 in x 19.1 mm (outer diameter 0.3239 m, wall 0.0191 m)."""

    outer_diameter: float = 0.3239
    wall: float = 0.0191
    youngs_modulus: float = 2.07e11
    steel_density: float = 7850.0
    water_density: float = 1025.0
    extra_mass_per_length: float = 0.0   # coating / contents [kg/m], 0 = bare empty pipe
    Ca: float = 1.0                      # normal added-mass coefficient
    Cd_n: float = 1.0
    Cd_t: float = 0.015
    damping_ratio: float = 0.05          # axial Kelvin-Voigt damping ratio per segment
    g: float = G

    @property
    def steel_area(self):
        d_o = self.outer_diameter
        d_i = d_o - 2.0 * self.wall
        return 0.25 * np.pi * (d_o ** 2 - d_i ** 2)

    @property
    def outer_area(self):
        return 0.25 * np.pi * self.outer_diameter ** 2

    @property
    def EA(self):
        return self.youngs_modulus * self.steel_area

    @property
    def mass_per_length(self):
        return self.steel_density * self.steel_area + self.extra_mass_per_length

    @property
    def added_mass_per_length(self):
        return self.Ca * self.water_density * self.outer_area

    @property
    def submerged_weight(self):
        """Submerged weight per metre w [N/m]."""
        return (self.mass_per_length - self.water_density * self.outer_area) * self.g


@dataclass(frozen=True)
class SeabedProperties:
    depth: float = 300.0
    stiffness: float = 2.0e5      # N/m per m of pipe (penetration w/k ~ 2.6 mm)
    damping: float = 2.0e4        # N s/m per m of pipe, vertical
    friction: float = 0.0         # linear horizontal friction N s/m per m (0 = none)
    smoothing: float = 1.0e-3     # m, smoothing of penetration / contact indicator


# ----------------------------------------------------------------------------- analytic


def catenary_from_top_tension(top_tension, height, w):
    """Inextensible catenary touching down tangentially: T_top = H + w h.

    Returns dict(H, a=H/w, suspended_length, layback (horizontal top-to-touchdown),
    top_angle_deg (from horizontal)).
    """
    H = top_tension - w * height
    if H <= 0:
        raise ValueError("top tension must exceed w * height")
    a = H / w
    s = np.sqrt(height ** 2 + 2.0 * a * height)
    return dict(H=H, a=a, suspended_length=s, layback=a * np.arccosh(1.0 + height / a),
                top_angle_deg=np.degrees(np.arctan2(s, a)), top_tension=top_tension)


def catenary_from_layback(layback, height, w):
    """Inextensible catenary touching down tangentially with a given horizontal
    top-to-touchdown distance: solves ``a acosh(1 + h/a) = layback``."""
    if layback <= height:
        raise ValueError("the layback of a catenary exceeds its height")
    a = brentq(lambda a: a * np.arccosh(1.0 + height / a) - layback, 1e-6 * height,
               1e9 * height, xtol=1e-10, rtol=1e-14)
    return catenary_from_top_tension(w * (a + height), height, w)


def catenary_from_length(length, span, height, w):
    """Inextensible catenary + lying part between an anchor on the seabed and a top point.

    ``span``: horizontal anchor-to-top distance, ``height``: top above seabed,
    ``length``: total length. Solves ``(L - s(a)) + a acosh(1 + h/a) = span`` for a = H/w.
    """
    def f(a):
        s = np.sqrt(height ** 2 + 2.0 * a * height)
        return (length - s) + a * np.arccosh(1.0 + height / a) - span

    a = brentq(f, 1e-3 * height, 1e6 * height, xtol=1e-10, rtol=1e-14)
    out = catenary_from_top_tension(w * a + w * height, height, w)
    out["lying_length"] = length - out["suspended_length"]
    out["touchdown_x"] = span - out["layback"]
    return out


def elastic_catenary_from_length(length, span, height, w, EA):
    """Extensible catenary + lying part (frictionless seabed, so the lying part carries H).

    With s the unstretched suspended length and a = H/w, the top is at
    ``z = a (sqrt(1 + (s/a)^2) - 1) + w s^2 / (2 EA)`` above the touchdown and
    ``x = a asinh(s/a) + H s / EA`` beyond it; the lying part is stretched by ``1 + H/EA``.
    """
    from scipy.optimize import fsolve

    guess = catenary_from_length(length, span, height, w)

    def f(y):
        a, s = y
        H = w * a
        zt = a * (np.sqrt(1.0 + (s / a) ** 2) - 1.0) + w * s ** 2 / (2.0 * EA)
        xt = (length - s) * (1.0 + H / EA) + a * np.arcsinh(s / a) + H * s / EA
        return [(zt - height) / height, (xt - span) / span]

    a, s = fsolve(f, [guess["a"], guess["suspended_length"]], xtol=1e-13)
    H = w * a
    T_top = np.hypot(H, w * s)
    return dict(H=H, a=a, suspended_length=s, lying_length=length - s, top_tension=T_top,
                layback=a * np.arcsinh(s / a) + H * s / EA,
                touchdown_x=(length - s) * (1.0 + H / EA),
                top_angle_deg=np.degrees(np.arctan2(w * s, H)))


def catenary_shape(s, lying_length, a, depth):
    """Points (x, z) at arclengths ``s`` from the anchor (anchor at (0, -depth))."""
    s = np.asarray(s, dtype=float)
    sig = np.clip(s - lying_length, 0.0, None)
    x = np.where(s <= lying_length, s, lying_length + a * np.arcsinh(sig / a))
    z = -depth + a * (np.sqrt(1.0 + (sig / a) ** 2) - 1.0)
    return np.stack([x, z], axis=-1)


# ----------------------------------------------------------------------------- model


@dataclass
class PipelineConfig:
    """Geometry of one lay configuration (anchor at (0, -depth), top at ``top``)."""

    n_segments: int = 40
    length: float = None            # unstretched total length [m]
    top: tuple = None               # ramp-tip position (x, z)
    pipe: PipeProperties = field(default_factory=PipeProperties)
    seabed: SeabedProperties = field(default_factory=SeabedProperties)


def nominal_config(n_segments=40, top_tension=1.3e6, lying_length=200.0, top_z=0.0,
                   pipe=None, seabed=None, layback=None):
    """Configuration giving ~``top_tension`` at a ramp tip at ``z = top_z`` (default sea level).

    Catenary touching down tangentially: H = T_top - w h (h from the tip to the resting
    height of the lying pipe); elastic stretch is included when choosing the length and the
    tip position. The pipe length is the (unstretched) suspended length plus
    ``lying_length`` on the seabed up to the anchor. Returns (config, inextensible catenary).
    """
    pipe = pipe or PipeProperties()
    seabed = seabed or SeabedProperties()
    h = top_z + seabed.depth
    w, EA = pipe.submerged_weight, pipe.EA
    h = h + w / seabed.stiffness     # the lying pipe rests w/k_soil below the seabed line
    if layback is None:
        cat = catenary_from_top_tension(top_tension, h, w)
    else:   # the layback fixes H instead of the top tension (inextensible estimate)
        cat = catenary_from_layback(layback, h, w)
    # elastic: keep H, stretch the suspended length s (unstretched) until it spans h
    H, a = cat["H"], cat["a"]
    s = brentq(lambda s: a * (np.sqrt(1 + (s / a) ** 2) - 1) + w * s ** 2 / (2 * EA) - h,
                0.5 * cat["suspended_length"], 1.5 * cat["suspended_length"])
    length = lying_length + s
    top = (lying_length * (1 + H / EA) + a * np.arcsinh(s / a) + H * s / EA, top_z)
    return PipelineConfig(n_segments, length, top, pipe, seabed), cat


class Pipeline:
    """Lumped-mass pipeline; symbolic forces in CasADi, static solver, simulation."""

    def __init__(self, config):
        self.cfg = config
        p, sb = config.pipe, config.seabed
        N = self.N = int(config.n_segments)
        self.l0 = config.length / N
        self.k = p.EA / self.l0
        m_seg = p.mass_per_length * self.l0
        self.c = 2.0 * p.damping_ratio * np.sqrt(self.k * m_seg)
        self.anchor = np.array([0.0, -sb.depth])
        self.nfree = N - 1
        self._build()

    # --- symbolic pieces -------------------------------------------------------------
    def _build(self):
        p, sb, N, l0 = self.cfg.pipe, self.cfg.seabed, self.N, self.l0
        n = self.nfree
        q = ca.SX.sym("q", 2 * n)          # free node positions, [x1, z1, x2, z2, ...]
        v = ca.SX.sym("v", 2 * n)
        top = ca.SX.sym("top", 4)          # ramp tip x, z, vx, vz
        anchor = ca.DM(self.anchor)
        P = [anchor] + [q[2 * i:2 * i + 2] for i in range(n)] + [top[0:2]]
        V = [ca.DM.zeros(2)] + [v[2 * i:2 * i + 2] for i in range(n)] + [top[2:4]]

        tangents, tensions, lengths = [], [], []
        for j in range(N):
            d = P[j + 1] - P[j]
            ln = ca.sqrt(ca.sumsqr(d))
            t = d / ln
            rate = ca.dot(V[j + 1] - V[j], t)
            T = self.k * (ln - l0) + self.c * rate
            tangents.append(t)
            tensions.append(T)
            lengths.append(ln)

        w = p.submerged_weight
        rho, D = p.water_density, p.outer_diameter
        eps_v = 1e-3
        e = sb.smoothing
        forces, accels = [], []
        for i in range(1, N):
            F = tensions[i] * tangents[i] - tensions[i - 1] * tangents[i - 1]
            F = F + ca.vertcat(0, -w * l0)
            # Morison drag, each adjacent half segment with its own tangent
            for j in (i - 1, i):
                t = tangents[j]
                vt = ca.dot(V[i], t)
                vn_vec = V[i] - vt * t
                vn = ca.sqrt(ca.sumsqr(vn_vec) + eps_v ** 2)
                half = 0.5 * lengths[j]
                F = F - 0.5 * rho * p.Cd_n * D * vn * vn_vec * half
                F = F - 0.5 * rho * p.Cd_t * np.pi * D * ca.sqrt(vt ** 2 + eps_v ** 2) * vt * t * half
            # seabed
            dpen = -sb.depth - P[i][1]
            pen = 0.5 * (dpen + ca.sqrt(dpen ** 2 + e ** 2))
            phi = 0.5 * (1.0 + dpen / ca.sqrt(dpen ** 2 + e ** 2))
            F = F + ca.vertcat(-sb.friction * l0 * phi * V[i][0],
                               sb.stiffness * l0 * pen - sb.damping * l0 * phi * V[i][1])
            forces.append(F)
            # mass: structural isotropic + added mass along the local normal
            tm = tangents[i - 1] + tangents[i]
            tm = tm / ca.sqrt(ca.sumsqr(tm))
            ms = p.mass_per_length * l0
            ma = p.added_mass_per_length * l0
            Ft = ca.dot(F, tm)
            accels.append(Ft * tm / ms + (F - Ft * tm) / (ms + ma))

        Fvec = ca.vertcat(*forces)
        acc = ca.vertcat(*accels)
        # reaction the pipe puts on the ramp tip (force on the ramp), without tip inertia:
        # top-segment axial force plus the weight of the tip's half segment
        top_force = -tensions[-1] * tangents[-1] + ca.vertcat(0, -0.5 * w * l0)
        self._q, self._v, self._top = q, v, top
        self.force_fn = ca.Function("force", [q, v, top], [Fvec])
        self.xdot_fn = ca.Function("xdot", [q, v, top], [ca.vertcat(v, acc)])
        self.tension_fn = ca.Function("tensions", [q, v, top], [ca.vertcat(*tensions)])
        self.top_force_fn = ca.Function("top_force", [q, v, top], [top_force])
        zero_v = ca.DM.zeros(2 * n)
        Fs = ca.substitute(Fvec, v, zero_v)
        Fs = ca.substitute(Fs, top[2:4], ca.DM.zeros(2))
        self._static_res = ca.Function("static_residual", [q, top], [Fs])
        self._static_jac = ca.Function("static_jacobian", [q, top], [ca.jacobian(Fs, q)])

    def casadi_model(self, x0=None):
        """:class:`Model` with states q, v (free nodes) and controls = tip x, z, vx, vz.

        The tip velocity is an input of its own (consistency with the tip position is up
        to whoever drives it: vessel motion / ramp kinematics / reel payout).
        """
        t = ca.SX.sym("t")
        x = ca.vertcat(self._q, self._v)
        n = self.nfree
        names = [f"{c}{i}" for i in range(1, n + 1) for c in ("x", "z")]
        state_names = names + ["v" + s for s in names]
        xdot = self.xdot_fn(self._q, self._v, self._top)
        outputs = {"top_tension": self.tension_fn(self._q, self._v, self._top)[-1],
                   "top_force_x": self.top_force_fn(self._q, self._v, self._top)[0],
                   "top_force_z": self.top_force_fn(self._q, self._v, self._top)[1]}
        return Model("pipeline", t, x, self._top, ca.SX(0, 1), xdot, state_names,
                     ["tip_x", "tip_z", "tip_vx", "tip_vz"], outputs=outputs, x0=x0)

    # --- statics ---------------------------------------------------------------------
    def initial_guess(self, top=None):
        top = np.asarray(self.cfg.top if top is None else top, dtype=float)
        sb, w = self.cfg.seabed, self.cfg.pipe.submerged_weight
        h = top[1] + sb.depth
        cat = catenary_from_length(self.cfg.length, top[0], h, w)
        s = np.arange(1, self.N) * self.l0
        return catenary_shape(s, cat["lying_length"], cat["a"], sb.depth).ravel()

    def solve_static(self, top=None, q0=None, tol=1e-6, max_iter=100):
        """Static shape for the ramp tip at ``top`` (default: config's). Returns a dict."""
        top = np.asarray(self.cfg.top if top is None else top, dtype=float)
        top4 = np.r_[top, 0.0, 0.0]
        q = self.initial_guess(top) if q0 is None else np.asarray(q0, float).copy()
        r = np.asarray(self._static_res(q, top4)).ravel()
        scale = self.cfg.pipe.submerged_weight * self.l0
        for it in range(max_iter):  # noqa: B007 -- the count is read after the loop
            if np.max(np.abs(r)) < tol * scale:
                break
            J = np.asarray(self._static_jac(q, top4))
            dq = np.linalg.solve(J, -r)
            step = min(1.0, 0.2 * self.l0 / max(np.max(np.abs(dq)), 1e-300))
            while True:
                qn = q + step * dq
                rn = np.asarray(self._static_res(qn, top4)).ravel()
                if np.linalg.norm(rn) < np.linalg.norm(r) or step < 1e-6:
                    break
                step *= 0.5
            q, r = qn, rn
        else:
            raise RuntimeError("static Newton did not converge")
        return self.report(q, top, iterations=it, residual=float(np.max(np.abs(r))))

    def report(self, q, top, v=None, **extra):
        top = np.asarray(top, float)
        v = np.zeros_like(q) if v is None else v
        top4 = np.r_[top[:2], top[2:4] if top.size == 4 else (0.0, 0.0)]
        T = np.asarray(self.tension_fn(q, v, top4)).ravel()
        Ftop = np.asarray(self.top_force_fn(q, v, top4)).ravel()
        nodes = np.vstack([self.anchor, np.reshape(q, (-1, 2)), top4[:2]])
        td = self.touchdown(nodes, H=-Ftop[0])
        out = dict(q=np.asarray(q, float), nodes=nodes, tensions=T,
                   top_tension=float(np.hypot(*Ftop)), top_segment_tension=float(T[-1]),
                   top_horizontal=float(-Ftop[0]), top_vertical=float(-Ftop[1]),
                   touchdown_x=td, layback=float(top4[0] - td),
                   top_angle_deg=float(np.degrees(np.arctan2(-Ftop[1], -Ftop[0]))))
        out.update(extra)
        return out

    def touchdown(self, nodes, H=None, lift=0.05):
        """Touchdown x: last node (from the anchor) within ``lift`` m of the resting height
        ``-depth - w/k_soil``, refined with the local catenary ``dz = dx^2 / (2 a)``,
        ``a = H / w``, through the first suspended node."""
        sb, w = self.cfg.seabed, self.cfg.pipe.submerged_weight
        zrest = -sb.depth - w / sb.stiffness
        low = nodes[:, 1] < zrest + lift
        if not low[0]:
            return float(nodes[0, 0])
        i = int(np.argmin(low)) - 1 if not low.all() else nodes.shape[0] - 1
        if H is None or i + 1 >= nodes.shape[0]:
            return float(nodes[i, 0])
        a = H / w
        dz = max(nodes[i + 1, 1] - zrest, 0.0)
        return float(max(nodes[i, 0], nodes[i + 1, 0] - np.sqrt(2.0 * a * dz)))

    # --- dynamics --------------------------------------------------------------------
    def simulate(self, q0, v0, top_motion, t_end, dt=0.05, rtol=1e-8, atol=1e-8):
        """Integrate with CVODES (BDF) from (q0, v0) over [0, t_end], output every ``dt``.

        ``top_motion(t) -> (x, z, vx, vz)`` of the ramp tip, written with CasADi-compatible
        operations (``ca.sin``, ...): it is evaluated symbolically (time is an augmented
        state), so the tip position and velocity are exact inside each step.
        Returns (times, states [q, v] per row, top-segment axial tension incl. damping).
        """
        n2 = 2 * self.nfree
        x = ca.SX.sym("x", 2 * n2)
        tau = ca.SX.sym("tau")
        top = ca.vertcat(*[ca.SX(c) if not isinstance(c, ca.SX) else c
                           for c in top_motion(tau)])
        ode = ca.vertcat(self.xdot_fn(x[:n2], x[n2:], top), 1.0)
        F = ca.integrator("F", "cvodes", {"x": ca.vertcat(x, tau), "ode": ode}, 0.0, dt,
                          {"abstol": atol, "reltol": rtol})
        top_num = ca.Function("top", [tau], [top])
        ts = np.arange(0.0, t_end + 0.5 * dt, dt)
        xs = np.empty((ts.size, 2 * n2))
        xs[0] = np.r_[q0, v0]
        tens = np.empty(ts.size)
        xa = np.r_[q0, v0, 0.0]
        for k in range(ts.size):
            if k:
                xa = np.asarray(F(x0=xa)["xf"]).ravel()
                xs[k] = xa[:-1]
            tk = np.asarray(top_num(ts[k])).ravel()
            tens[k] = float(self.tension_fn(xs[k, :n2], xs[k, n2:], tk)[-1])
        return ts, xs, tens
