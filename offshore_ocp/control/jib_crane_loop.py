"""Closed-loop stabilisation of the jib crane's load, the scheme of section 10.3.5 (Fig. 10.30).

Three independent controllers, one per drive; each drive's commanded angle is its drive
function (feedforward, e.g. the quasi-static IK drives of 10.3.3 or the IPOPT optimum)
plus the correction of its controller, and the set-points are the load's rest
coordinates (10.72), alpha_t = z_L0, theta_t = x_L0, gamma_t = y_L0:

    drum alpha   <- z error            (vertical)
    theta        <- radial error       (along the jib's radial direction, x at slewing 0)
    gamma        <- tangential error   (horizontal, perpendicular to it, y at slewing 0)

Each controller works in metres: its error is the load's position error projected on
its axis, its output a displacement of the rope's end (or of the rope) in metres, turned
into an angle correction by dividing by the drive's sensitivity at the rest configuration,

    s_theta = e_r . d r_D / d theta,   s_gamma = e_t . d r_D / d gamma,
    s_alpha = d z_L / d alpha = r_B (1 + m g / EA)      (hauling rope in raises the load).

The signs come out of the geometry (:func:`drive_sensitivities`): at slewing 0 tilting
theta positive moves D along +x' = +x (s_theta = +L_D), gamma positive moves D along
+y' = -y (the jib-tip frame has z' down, so y' = -y: s_gamma = -L_D), so the gamma loop
has a negative gain from the y error to the angle.

The drives stay kinematic (their accelerations are the plant's inputs); each follows its
commanded angle through a servo (:func:`servo_plant`), a critically damped second-order
tracking law of bandwidth w_s with the reference's rate and acceleration fed forward,

    a = a_ref + 2 w_s (v_ref - q') + w_s^2 (q_ref - q),

limited to the drive limits of the problem file: a braking curve for large errors (so an
acceleration-limited drive does not overshoot), a rate limit (the acceleration is bounded
by k_v (v_max - q') and k_v (-v_max - q')), then the acceleration limit; the commanded
angle is kept within the angle limit by the controller. Between samples the reference is
held as the quadratic q_ref = q_k + v_k tau + a_k tau^2 / 2 (tau the time since the
sample) - exact for drives with piecewise-constant accelerations aligned with the
controller period, so with zero corrections the servo reproduces the drive exactly. The
correction itself is sent with its backward-difference rate (a ramp, not a staircase).

Gains (:func:`rule_gains`): horizontal loops from the pendulum frequency sqrt(g / l) and
the drag; the drum loop from the rope-load axial frequency sqrt(c_l / m), with the z
measurement low-passed below that lightly damped mode. :func:`linear_margins` gives the
linearised loops' margins. :class:`JibCraneLoop` puts it together (plant on a possibly
scaled sea, servos, controller, simulator, metrics).
"""
import math
from dataclasses import dataclass, field, replace

import casadi as ca
import numpy as np

from ..models.jib_crane import jib_crane_model, point_D
from .closed_loop import ClosedLoopSimulator
from .pid import PID

# drive angle -> (rate state, acceleration control)
DRIVES = {"drum_angle": ("drum_speed", "drum_acceleration"),
          "theta": ("theta_rate", "theta_acceleration"),
          "gamma": ("gamma_rate", "gamma_acceleration")}
AXIS_OF_DRIVE = {"drum_angle": "z", "theta": "radial", "gamma": "tangential"}
MEASURED = ("load_x", "load_y", "load_z")
DOF = ("surge", "sway", "heave", "roll", "pitch", "yaw")


# ---- feedforward: drive functions ---------------------------------------------------------
class DriveTrajectory:
    """One drive function: angle(t), rate(t), acceleration(t) (vectorised callables)."""

    def __init__(self, angle, rate, acceleration, horizon=math.inf):
        self._q, self._v, self._a = angle, rate, acceleration
        self.horizon = float(horizon)

    def angle(self, t):
        return self._q(t)

    def rate(self, t):
        return self._v(t)

    def acceleration(self, t):
        return self._a(t)

    @classmethod
    def zero(cls):
        z = (lambda t: np.zeros_like(np.asarray(t, dtype=float)) + 0.0)
        return cls(z, z, z)

    @classmethod
    def piecewise_quadratic(cls, t, angle, rate, acceleration=None):
        """Segments between the nodes t_i: q_i + v_i tau + a_i tau^2 / 2, v_i + a_i tau, a_i.

        ``acceleration`` (per node, the value on the segment starting there) defaults to
        the mean (v_{i+1} - v_i) / h_i, so the rates match at every node; for a drive with
        piecewise-constant accelerations integrated by RK4 both are the same and the
        segments reproduce the angles exactly."""
        t = np.asarray(t, dtype=float)
        q = np.asarray(angle, dtype=float)
        v = np.asarray(rate, dtype=float)
        if not (t.shape == q.shape == v.shape) or t.size < 2:
            raise ValueError("t, angle and rate must be 1-D arrays of the same length >= 2")
        h = np.diff(t)
        if np.any(h <= 0):
            raise ValueError("t must be strictly increasing")
        if acceleration is None:
            a = np.diff(v) / h
        else:
            a = np.asarray(acceleration, dtype=float)[:-1] if len(acceleration) == t.size \
                else np.asarray(acceleration, dtype=float)
        tol = 1e-9 * max(1.0, abs(t[-1]))

        def segment(tt):
            tt = np.asarray(tt, dtype=float)
            if np.any(tt < t[0] - tol) or np.any(tt > t[-1] + tol):
                raise ValueError(f"the drive function covers <{t[0]:g}, {t[-1]:g}> s, asked for "
                                 f"t in <{np.min(tt):g}, {np.max(tt):g}>")
            i = np.clip(np.searchsorted(t, tt + tol, side="right") - 1, 0, h.size - 1)
            return i, tt - t[i]

        def qf(tt):
            i, tau = segment(tt)
            return q[i] + v[i] * tau + 0.5 * a[i] * tau ** 2

        def vf(tt):
            i, tau = segment(tt)
            return v[i] + a[i] * tau

        def af(tt):
            i, _ = segment(tt)
            return a[i]

        return cls(qf, vf, af, horizon=t[-1])


class Feedforward(dict):
    """The three drive functions by angle name (drum_angle, theta, gamma)."""

    def __init__(self, drives, source=""):
        super().__init__(drives)
        missing = set(DRIVES) - set(self)
        if missing:
            raise ValueError(f"feedforward lacks {sorted(missing)}")
        self.source = source

    @property
    def horizon(self):
        return min(d.horizon for d in self.values())

    def sample(self, t):
        """(angles, rates, accelerations) at t, each an array in DRIVES order."""
        return (np.array([float(self[n].angle(t)) for n in DRIVES]),
                np.array([float(self[n].rate(t)) for n in DRIVES]),
                np.array([float(self[n].acceleration(t)) for n in DRIVES]))

    @classmethod
    def idle(cls):
        return cls({n: DriveTrajectory.zero() for n in DRIVES}, source="idle")

    @classmethod
    def from_result(cls, result, source="result"):
        """From an optimisation/simulation Result (``result.t``, ``result.x`` drive states):
        piecewise-quadratic segments between its integration nodes."""
        return cls({n: DriveTrajectory.piecewise_quadratic(result.t, result.x[n], result.x[rate])
                    for n, (rate, _) in DRIVES.items()}, source=source)

    @classmethod
    def from_ik(cls, ik, source="quasi-static IK (10.3.3)"):
        """From :class:`offshore_ocp.devices.jib_crane_ik.IkDrives` (its cubic splines)."""
        return cls({n: DriveTrajectory(lambda t, n=n: ik.angle(n, t), lambda t, n=n: ik.rate(n, t),
                                       lambda t, n=n: ik.acceleration(n, t), horizon=ik.horizon)
                    for n in DRIVES}, source=source)

    @classmethod
    def from_samples(cls, t, drives, source="samples"):
        """``drives``: {angle name: (angle, rate[, acceleration]) arrays over t}."""
        return cls({n: DriveTrajectory.piecewise_quadratic(t, *drives[n]) for n in DRIVES},
                   source=source)


# ---- drive limits and the servo -----------------------------------------------------------
@dataclass(frozen=True)
class DriveLimit:
    angle: float = math.inf          # |q| <= angle (rad)
    rate: float = math.inf           # |q'| <= rate (rad/s)
    acceleration: float = math.inf   # |q''| <= acceleration (rad/s^2)


def drive_limits(cfg, params):
    """The drive limits of a jib crane problem file (``cfg.limits``) by angle name."""
    lim, r = cfg.limits, params.drum_radius
    inf = math.inf
    rad = (lambda v: inf if v is None else math.radians(v))
    drum = DriveLimit(inf, inf if lim.rope_speed is None else lim.rope_speed / r,
                      inf if lim.rope_acceleration is None else lim.rope_acceleration / r)
    element = DriveLimit(rad(lim.element_angle_deg), rad(lim.element_rate_deg_s),
                         rad(lim.element_acceleration_deg_s2))
    return {"drum_angle": drum, "theta": element, "gamma": element}


def servo_plant(model, bandwidth, limits=None, rate_gain=None, braking=0.5):
    """The jib crane ``model`` with its three drives behind position servos.

    Inputs (in DRIVES order, per drive) ``<angle>_ref``, ``<rate>_ref``, ``<acceleration>_ref``
    (the reference's value, rate and acceleration at the sample) and last ``hold_start``
    (the sample time t_k); between samples the reference is the quadratic extrapolation
    from t_k. ``bandwidth``: w_s (rad/s, one value or a dict by angle name); ``limits``:
    {angle: DriveLimit}; ``rate_gain``: k_v of the rate limiter (1/s, default 2.5 w_s).
    The law is written as a cascade, a = a_ref + 2 w_s (v_ref + v_e - q'), v_e = w_s e / 2
    (e = q_ref - q), which is the critically damped law above; with an acceleration limit
    and ``braking`` = k > 0, v_e is capped by the braking curve sqrt(2 k a_max |e|) (the
    rate from which the drive can stop within e using the fraction k of its acceleration
    limit), so a large error does not make the accelerations saturate and the angle
    overshoot. In the linear range (|e| < 8 k a_max / w_s^2) both are the same.
    Outputs: the model's (with the servo's accelerations as the drives' accelerations)
    plus ``<angle>_reference``.
    """
    from ..models.model import Model

    limits = limits or {}
    t, x, p = model.t, model.x.vector, model.p.vector
    hold = ca.SX.sym("hold_start")
    tau = t - hold
    ref_syms, acc, refs = [], {}, {}
    for angle, (rate, control) in DRIVES.items():
        w = float(bandwidth[angle] if isinstance(bandwidth, dict) else bandwidth)
        kv = 2.5 * w if rate_gain is None else float(rate_gain)
        qc, vc, ac = (ca.SX.sym(f"{angle}_ref"), ca.SX.sym(f"{rate}_ref"), ca.SX.sym(f"{control}_ref"))
        ref_syms += [qc, vc, ac]
        q_ref = qc + vc * tau + 0.5 * ac * tau ** 2
        v_ref = vc + ac * tau
        q, v = model.x[angle], model.x[rate]
        lim = limits.get(angle, DriveLimit())
        e = q_ref - q
        if braking and math.isfinite(lim.acceleration):
            # linear w/2 e for small errors, the braking curve sqrt(2 k a_max |e|) beyond
            v_e = ca.sign(e) * ca.fmin(0.5 * w * ca.fabs(e), ca.sqrt(2 * braking * lim.acceleration * ca.fabs(e)))
        else:
            v_e = 0.5 * w * e
        a = ac + 2.0 * w * (v_ref + v_e - v)       # = ac + 2 w (v_ref - v) + w^2 e when linear
        if math.isfinite(lim.rate):
            a = ca.fmin(a, kv * (lim.rate - v))
            a = ca.fmax(a, kv * (-lim.rate - v))
        if math.isfinite(lim.acceleration):
            a = ca.fmin(ca.fmax(a, -lim.acceleration), lim.acceleration)
        acc[control] = a
        refs[angle] = q_ref
    u_model = ca.vertcat(*[acc[c] for c in model.u.names])
    u = ca.vertcat(*ref_syms, hold)
    xdot = model.rhs(t, x, u_model, p)
    y = model.outputs(t, x, u_model, p)
    outputs = {name: y[i] for i, name in enumerate(model.output_names)}
    outputs.update({f"{angle}_reference": refs[angle] for angle in DRIVES})
    names = [s.name() for s in ref_syms] + ["hold_start"]
    servo = Model(f"{model.name}_servo", t, x, u, p, xdot, model.x.names, names, model.p.names,
                  model.param_values, outputs, x0=model.x0, complete_initial=model.complete_initial)
    servo.info = dict(model.info, servo_bandwidth=bandwidth, limits=limits)
    return servo


# ---- geometry: sensitivities and frequencies ----------------------------------------------
def drive_sensitivities(params, motion):
    """Axes and sensitivities of the three loops at the rest configuration (t = 0, drives 0).

    Returns radial/tangential unit vectors (horizontal; at slewing phi e_r = (cos phi,
    sin phi, 0), e_t = (-sin phi, cos phi, 0)), the Jacobian d r_D / d(theta, gamma) (3x2)
    and the scalar sensitivities s_theta = e_r . d r_D/d theta, s_gamma = e_t . d r_D/d gamma
    (m/rad) and s_alpha = d z_L / d alpha = r_B (1 + m g / EA) (m/rad).
    """
    t, th, ga = ca.SX.sym("t"), ca.SX.sym("th"), ca.SX.sym("ga")
    rD = point_D(params, motion, t, th, ga)
    J = np.asarray(ca.Function("J", [t, th, ga], [ca.jacobian(rD, ca.vertcat(th, ga))])(0.0, 0.0, 0.0))
    phi = params.slewing_angle
    e_r = np.array([math.cos(phi), math.sin(phi), 0.0])
    e_t = np.array([-math.sin(phi), math.cos(phi), 0.0])
    s_alpha = params.drum_radius * (1.0 + params.load_mass * params.gravity / params.rope_EA)
    return {"radial": e_r, "tangential": e_t, "jacobian": J,
            "theta": float(e_r @ J[:, 0]), "gamma": float(e_t @ J[:, 1]), "drum_angle": s_alpha}


def loop_frequencies(model, params):
    """Pendulum frequency sqrt(g / l) (l = |r_D0 - r_L0|), the drag rate d = drag / m, and the
    rope-load axial frequency sqrt(c_l / m) with its damping ratio, of the rest configuration."""
    info = model.info
    length = float(np.linalg.norm(np.asarray(info["r_D0"]) - np.asarray(info["r_L0"])))
    m = params.load_mass
    w_a = math.sqrt(info["rope_stiffness"] / m)
    return {"pendulum_length_m": length, "pendulum_rad_s": math.sqrt(params.gravity / length),
            "drag_rate_1_s": params.drag / m, "axial_rad_s": w_a,
            "axial_damping_ratio": info["rope_damping"] / (2.0 * math.sqrt(info["rope_stiffness"] * m))}


@dataclass(frozen=True)
class LoopGains:
    """Gains of one loop in metres of correction per metre of load error (kp), per metre
    second (ki, 1/s) and per metre/second of load velocity (kd, s)."""

    kp: float
    ki: float = 0.0
    kd: float = 0.0
    derivative_filter: float = None     # Tf, s (None: PID's default kd / (10 kp))

    def as_dict(self):
        return {"kp": self.kp, "ki": self.ki, "kd": self.kd, "derivative_filter": self.derivative_filter}


@dataclass(frozen=True)
class GainRule:
    """The tuning rules (see :func:`rule_gains`)."""

    p_factor: float = 2.5          # P: closed-loop pendulum frequency = p_factor w_p
    pid_factor: float = 1.5        # PID: triple closed-loop pole at -pid_factor w_p
    z_kp: float = 1.0              # drum loop proportional gain
    z_ki_factor: float = 0.25      # drum loop ki = z_ki_factor w_a (PI corner ki/kp = w_a / 4)
    z_filter_factor: float = 0.25  # z measurement low-pass at z_filter_factor w_a


def rule_gains(freqs, kind, rule=GainRule()):
    """Gains by the rules, from :func:`loop_frequencies`.

    Horizontal loops (radial, tangential): the load is a damped pendulum driven by the
    rope's end, x_L / x_D = w_p^2 / (s^2 + d s + w_p^2). With u = x_D correction:

    - P: s^2 + d s + w_p^2 (1 + kp) puts the closed-loop natural frequency at k w_p for
      kp = k^2 - 1 (k = ``p_factor``);
    - PID: s^3 + (d + w_p^2 kd) s^2 + w_p^2 (1 + kp) s + w_p^2 ki = (s + k w_p)^3 for
      kp = 3 k^2 - 1, ki = k^3 w_p, kd = (3 k w_p - d) / w_p^2 (k = ``pid_factor``).

    Drum loop (z): the load follows the rope length through the rope-load axial mode
    (w_a, lightly damped), which a stiff winch servo would excite: the z measurement is
    low-passed (critically damped, 2nd order) at ``z_filter_factor`` w_a and the loop is
    kept well below w_a: P kp = ``z_kp``; PID: kp = ``z_kp``, ki = ``z_ki_factor`` w_a and
    no derivative (a derivative would amplify the rope resonance).
    """
    wp, d, wa = freqs["pendulum_rad_s"], freqs["drag_rate_1_s"], freqs["axial_rad_s"]
    if kind == "p":
        k = rule.p_factor
        h = LoopGains(k ** 2 - 1.0)
        z = LoopGains(rule.z_kp)
    elif kind == "pid":
        k = rule.pid_factor
        h = LoopGains(3 * k ** 2 - 1.0, k ** 3 * wp, max(0.0, (3 * k * wp - d) / wp ** 2))
        z = LoopGains(rule.z_kp, rule.z_ki_factor * wa, 0.0)
    else:
        raise ValueError(f"kind {kind!r}: expected 'p' or 'pid'")
    return {"radial": h, "tangential": h, "z": z, "z_filter_rad_s": rule.z_filter_factor * wa}


def linear_margins(freqs, gains, servo_bandwidth, period, delay=0.0, frequencies=(0.52, 1.04, 1.56),
                   correction_rate=True):
    """Gain and phase margins of the linearised loops and the disturbance attenuation
    |1 / (1 + L(j w))| at the wave frequencies.

    Horizontal: L = C(s) S(s) G_p(s) e^{-s (T/2 + delay)}, G_p the damped pendulum;
    z: L = C(s) S(s) A(s) F(s) e^{-s (T/2 + delay)}, A the rope-load axial mode and F the
    measurement filter; S = (w_s^2 + 2 w_s s e^{-sT/2}) / (s + w_s)^2 the servo's response to
    the corrections with their backward-difference rate (w_s^2 / (s + w_s)^2 without it),
    T/2 the zero-order hold's delay.
    """
    w = np.logspace(-3, 3, 60001)
    s = 1j * w
    wp, d = freqs["pendulum_rad_s"], freqs["drag_rate_1_s"]
    wa, za = freqs["axial_rad_s"], freqs["axial_damping_ratio"]
    out = {}
    for axis in ("radial", "z"):
        g = gains[axis]
        ws = servo_bandwidth["theta" if axis == "radial" else "drum_angle"] \
            if isinstance(servo_bandwidth, dict) else servo_bandwidth
        tf = g.derivative_filter if g.derivative_filter is not None else (g.kd / (10 * g.kp) if g.kp else 0.0)
        C = g.kp + g.ki / s + g.kd * s / (1 + tf * s)
        # servo: a = w^2 (r - q) + 2 w (rho - q'), rho the corrections' backward-difference
        # rate ~ s e^{-sT/2} r (or 0 when the corrections are a plain staircase)
        rho = s * np.exp(-s * period / 2) if correction_rate else 0.0
        S = (ws ** 2 + 2 * ws * rho) / (s + ws) ** 2
        E = np.exp(-s * (period / 2 + delay))
        if axis == "radial":
            P = wp ** 2 / (s ** 2 + d * s + wp ** 2)
        else:
            wf = gains.get("z_filter_rad_s")
            F = 1.0 if wf is None else wf ** 2 / (s + wf) ** 2
            P = (wa ** 2 + 2 * za * wa * s) / (s ** 2 + 2 * za * wa * s + wa ** 2) * F
        L = C * S * P * E
        mag, ph = np.abs(L), np.unwrap(np.angle(L))
        cross = np.where(np.diff(np.sign(ph + np.pi)) != 0)[0]
        gm = float(min(1.0 / mag[i] for i in cross)) if cross.size else math.inf
        unit = np.where(np.diff(np.sign(mag - 1.0)) != 0)[0]
        pm = float(min(np.degrees(np.pi + ph[i]) for i in unit)) if unit.size else math.inf
        att = [float(abs(1.0 / (1.0 + np.interp(f, w, L.real) + 1j * np.interp(f, w, L.imag))))
               for f in frequencies]
        out["horizontal" if axis == "radial" else "z"] = {
            "gain_margin": gm, "phase_margin_deg": pm,
            "max_sensitivity": float(np.max(1.0 / np.abs(1.0 + L))),
            "attenuation_at_rad_s": dict(zip([float(f) for f in frequencies], att))}
    return out


# ---- the controller -----------------------------------------------------------------------
class LowPass2:
    """Discrete critically damped 2nd-order low-pass: two first-order stages, each the
    exact zero-order-hold discretisation of w / (s + w)."""

    def __init__(self, bandwidth, dt):
        self.a = math.exp(-float(bandwidth) * float(dt))
        self.reset()

    def reset(self, value=None):
        self.y1 = self.y2 = value

    def __call__(self, x):
        if self.y1 is None:
            self.y1 = self.y2 = float(x)
        a = self.a
        self.y1 = a * self.y1 + (1 - a) * x
        self.y2 = a * self.y2 + (1 - a) * self.y1
        return self.y2


class JibCraneController:
    """The three loops of Fig. 10.30 around the feedforward drive functions.

    ``controller(t, {"load_x", "load_y", "load_z"}) -> u`` for :func:`servo_plant`.
    ``loops``: {"z", "radial", "tangential"} -> :class:`PID` or None (no feedback on that
    axis). ``target``: the load's set-point (3,), the rest position r_L0. ``sensitivity``:
    :func:`drive_sensitivities`. ``limits``: {angle: DriveLimit}; the commanded angle is
    clipped to the angle limit and the controller's output saturation follows (anti-windup
    acts on it). ``max_correction``: optional extra bound on each loop's output, m.
    ``z_filter``: bandwidth (rad/s) of the z measurement's low-pass, None for none.
    ``correction_rate``: also send the corrections' rate (backward difference over one
    period) to the servo, so its reference between samples is a ramp rather than a
    staircase; a staircase makes the servo's acceleration jitter by about w_s^2 x (the
    correction's step per period), enough to hit the element's 20 deg/s^2 limit.
    """

    def __init__(self, feedforward, loops, target, sensitivity, limits=None, period=0.01,
                 z_filter=None, max_correction=None, correction_rate=True):
        self.feedforward = feedforward
        self.correction_rate = bool(correction_rate)
        self.loops = {axis: loops.get(axis) for axis in ("z", "radial", "tangential")}
        self.target = np.asarray(target, dtype=float).reshape(3)
        self.sens = sensitivity
        self.limits = limits or {}
        self.period = float(period)
        self.z_filter = None if z_filter is None else LowPass2(z_filter, period)
        self.max_correction = max_correction or {}
        self.reset()

    def reset(self):
        for pid in self.loops.values():
            if pid is not None:
                pid.reset()
        if self.z_filter is not None:
            self.z_filter.reset()
        self.previous = None          # last angle corrections (for their rate)

    def errors(self, r_L):
        """A position (3,) as coordinates on the three loop axes (z, radial, tangential), m;
        the loops' errors are these coordinates of the target minus those of the load."""
        return {"z": float(r_L[2]), "radial": float(self.sens["radial"] @ r_L),
                "tangential": float(self.sens["tangential"] @ r_L)}

    def __call__(self, t, measurement):
        r_L = np.array([measurement[n] for n in MEASURED])
        if self.z_filter is not None:
            r_L[2] = self.z_filter(r_L[2])
        y = self.errors(r_L)
        ref = self.errors(self.target)
        q_ff, v_ff, a_ff = self.feedforward.sample(t)
        q_cmd = q_ff.copy()
        corrections = {}
        for i, angle in enumerate(DRIVES):
            axis = AXIS_OF_DRIVE[angle]
            pid = self.loops[axis]
            lim = self.limits.get(angle, DriveLimit())
            s = self.sens[angle]
            if pid is not None:
                lo, hi = (-lim.angle - q_ff[i]) * s, (lim.angle - q_ff[i]) * s
                lo, hi = min(lo, hi), max(lo, hi)
                cap = self.max_correction.get(axis)
                if cap is not None:
                    lo, hi = max(lo, -cap), min(hi, cap)
                corrections[axis] = pid.update(ref[axis], y[axis], lo, hi)
                q_cmd[i] += corrections[axis] / s
            q_cmd[i] = min(max(q_cmd[i], -lim.angle), lim.angle)
        delta = q_cmd - q_ff
        v_cmd = v_ff.copy()
        if self.correction_rate and self.previous is not None:
            v_cmd += (delta - self.previous) / self.period      # ramp, not staircase
        self.previous = delta
        u = np.empty(10)
        u[0:9:3], u[1:9:3], u[2:9:3], u[9] = q_cmd, v_cmd, a_ff, t
        return u


# ---- the whole loop -----------------------------------------------------------------------
def scaled_motion(motion, factor):
    """The deck motion with every harmonic amplitude (translations and angles) times ``factor``."""
    return replace(motion, **{name: replace(getattr(motion, name),
                                            amplitudes=tuple(factor * a for a in getattr(motion, name).amplitudes))
                              for name in DOF})


def load_error_metrics(result, target, windows=(20.0, 60.0)):
    """Per window <0, T>: RMS and peak of the load error in x, y, z (m), the RMS of its norm,
    the goal (10.59) int |r_L - r_target|^2 dt (m^2 s) and eta (10.58) min/max.
    Windows longer than the run are skipped. Integrals are trapezoidal on the fine grid."""
    t = result.t
    e = np.vstack([result.y[n] for n in MEASURED]) - np.asarray(target).reshape(3, 1)
    out = {}
    for T in windows:
        if T > t[-1] + 1e-9:
            continue
        m = t <= T + 1e-9
        tt, ee = t[m], e[:, m]
        dur = tt[-1] - tt[0]
        ms = np.trapezoid(ee ** 2, tt, axis=1) / dur
        eta = result.y["dynamic_coefficient"][m]
        out[f"{T:g}s"] = {
            "rms_m": {a: float(np.sqrt(v)) for a, v in zip("xyz", ms)},
            "peak_m": {a: float(np.max(np.abs(ee[i]))) for i, a in enumerate("xyz")},
            "rms_norm_m": float(np.sqrt(ms.sum())),
            "goal": float(np.trapezoid((ee ** 2).sum(axis=0), tt)),
            "eta_min": float(eta.min()), "eta_max": float(eta.max()),
        }
    return out


def drive_usage(result, limits):
    """Peak |angle|, |rate|, |acceleration| of each drive and the fraction of fine steps
    at the rate / acceleration limit."""
    out = {}
    for angle, (rate, control) in DRIVES.items():
        lim = limits.get(angle, DriveLimit())
        q, v, a = result.y[angle], result.y[rate], result.y[control]
        out[angle] = {"peak_angle": float(np.abs(q).max()), "peak_rate": float(np.abs(v).max()),
                      "peak_acceleration": float(np.abs(a).max()),
                      "rate_limit": lim.rate, "acceleration_limit": lim.acceleration,
                      "at_rate_limit": float(np.mean(np.abs(v) > 0.999 * lim.rate)) if math.isfinite(lim.rate) else 0.0,
                      "at_acceleration_limit": float(np.mean(np.abs(a) > 0.999 * lim.acceleration))
                      if math.isfinite(lim.acceleration) else 0.0}
    return out


@dataclass
class LoopRun:
    case: str
    result: object
    metrics: dict
    usage: dict
    gains: dict = field(default_factory=dict)


CASES = ("idle", "open-loop", "p", "pid")


class JibCraneLoop:
    """The jib crane on a (possibly mismatched) sea, its servos, a sampled controller.

    ``params`` the crane (JibCraneParameters), ``motion`` the plant's deck motion (the
    real sea), ``nominal_motion`` the sea the drive functions were computed for: the
    set-point is the nominal model's rest position r_L0 and the loops' sensitivities are
    those of the nominal rest configuration. ``limits``: {angle: DriveLimit}.
    ``servo_bandwidth`` rad/s (one value or by angle), ``period`` the controller period (s),
    ``substeps`` RK4 steps per period, ``delay`` measurement delay (s).
    """

    def __init__(self, params, motion, limits=None, nominal_motion=None, servo_bandwidth=20.0,
                 period=0.01, substeps=4, delay=0.0, rate_gain=None, braking=0.5, rule=GainRule()):
        self.params = params
        self.motion = motion
        self.nominal_motion = motion if nominal_motion is None else nominal_motion
        self.limits = limits or {}
        self.servo_bandwidth = servo_bandwidth
        self.period, self.substeps, self.delay = float(period), int(substeps), float(delay)
        self.plant = jib_crane_model(params, motion)
        self.nominal = self.plant if nominal_motion is None else jib_crane_model(params, self.nominal_motion)
        self.target = np.asarray(self.nominal.info["r_L0"], dtype=float)
        self.servo = servo_plant(self.plant, servo_bandwidth, self.limits, rate_gain, braking)
        self.sim = ClosedLoopSimulator(self.servo, self.period, self.substeps, measured=MEASURED,
                                       delay=self.delay)
        self.sensitivity = drive_sensitivities(params, self.nominal_motion)
        self.frequencies = loop_frequencies(self.nominal, params)
        self.rule = rule

    @classmethod
    def from_ocp(cls, ocp, wave_scale=1.0, **options):
        """From a jib crane Ocp (``load_problem``): its crane, its limits, its sea scaled by
        ``wave_scale`` as the plant's sea (the Ocp's own sea is the nominal one)."""
        params, motion = ocp.info["parameters"], ocp.info["motion"]
        cfg = ocp.info.get("config")
        limits = options.pop("limits", None) or (drive_limits(cfg, params) if cfg is not None else {})
        plant_motion = motion if wave_scale == 1.0 else scaled_motion(motion, wave_scale)
        return cls(params, plant_motion, limits=limits,
                   nominal_motion=None if wave_scale == 1.0 else motion, **options)

    def gains(self, kind):
        return rule_gains(self.frequencies, kind, self.rule)

    def margins(self, kind, gains=None):
        return linear_margins(self.frequencies, gains or self.gains(kind), self.servo_bandwidth,
                              self.period, self.delay)

    def controller(self, feedforward, kind="pid", gains=None, anti_windup="back-calculation",
                   max_correction=None):
        """A :class:`JibCraneController`: kind "open-loop" (feedforward only), "p" or "pid"."""
        if kind in ("open-loop", "idle"):
            return JibCraneController(feedforward, {}, self.target, self.sensitivity, self.limits,
                                      self.period)
        gains = gains or self.gains(kind)
        loops = {}
        for axis in ("z", "radial", "tangential"):
            g = gains.get(axis)
            if g is None:
                continue
            loops[axis] = PID(g.kp, g.ki, g.kd, self.period, derivative_filter=g.derivative_filter,
                              anti_windup=anti_windup)
        return JibCraneController(feedforward, loops, self.target, self.sensitivity, self.limits,
                                  self.period, z_filter=gains.get("z_filter_rad_s"),
                                  max_correction=max_correction)

    def initial_state(self, feedforward):
        """The plant's start: load at its rest position, drives at the feedforward's angles
        and rates at t = 0, load velocity completed by the model (moving with the rope's end)."""
        x0 = np.array(self.plant.x0, dtype=float)
        q, v, _ = feedforward.sample(0.0)
        ix = self.plant.x.index
        for i, (angle, (rate, _)) in enumerate(DRIVES.items()):
            x0[ix(angle)], x0[ix(rate)] = q[i], v[i]
        fn, _ = self.plant.complete_initial
        return np.asarray(fn(x0), dtype=float).ravel()

    def run(self, feedforward, kind, t_end, gains=None, x0=None, windows=(20.0, 60.0), **controller_options):
        """Simulate one case: "idle" (drives at rest), "open-loop" (feedforward only), "p", "pid"."""
        if kind not in CASES:
            raise ValueError(f"case {kind!r}: expected one of {', '.join(CASES)}")
        if kind == "idle":
            feedforward = Feedforward.idle()
        if t_end > feedforward.horizon + 1e-9:
            raise ValueError(f"the feedforward covers {feedforward.horizon:g} s, asked for {t_end:g} s")
        gains = gains or (self.gains(kind) if kind in ("p", "pid") else {})
        ctrl = self.controller(feedforward, kind, gains, **controller_options)
        x0 = self.initial_state(feedforward) if x0 is None else x0
        res = self.sim.run(ctrl, t_end, x0=x0)
        return LoopRun(kind, res, load_error_metrics(res, self.target, windows),
                       drive_usage(res, self.limits), gains)
