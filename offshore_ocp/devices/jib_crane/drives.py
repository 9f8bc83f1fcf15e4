"""The jib crane's drives in closed loop: drive functions as feedforward, the drive limits
of a problem file, and the servo that makes a kinematic drive follow its commanded angle
(see ``loop.py`` for the whole scheme of section 10.3.5)."""
import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

# drive angle -> (rate state, acceleration control)
DRIVES = {"drum_angle": ("drum_speed", "drum_acceleration"),
          "theta": ("theta_rate", "theta_acceleration"),
          "gamma": ("gamma_rate", "gamma_acceleration")}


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
        """From :class:`offshore_ocp.devices.jib_crane_ik.IkDriveFunctions` (its cubic splines)."""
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


def limits_by_drive(cfg, params):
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
    from ...models.model import Model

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
    servo.rest = model.rest
    return servo


