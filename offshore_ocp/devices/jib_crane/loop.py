"""Closed-loop stabilisation of the jib crane's load, the scheme of section 10.3.5 (Fig. 10.30).

Three independent controllers, one per drive; each drive's commanded angle is its drive
function (feedforward, e.g. the quasi-static IK drive functions of 10.3.3 or the IPOPT optimum)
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
scaled sea, servos, controller, the loop engine stepped around it, metrics).
"""
import math
import time
from dataclasses import dataclass, field, replace

import numpy as np

from ...control.pid import PID
from ...control.stepped_loop import run_controller, stepped_engine
from .drives import DRIVES, DriveLimit, Feedforward, limits_by_drive, servo_plant
from .gains import GainRule, drive_sensitivities, linear_margins, loop_frequencies, rule_gains
from .model import jib_crane_model

AXIS_OF_DRIVE = {"drum_angle": "z", "theta": "radial", "gamma": "tangential"}
MEASURED = ("load_x", "load_y", "load_z")
DOF = ("surge", "sway", "heave", "roll", "pitch", "yaw")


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
        self.y1, self.y2 = low_pass_stages(self.a, self.y1, self.y2, x)
        return self.y2


def low_pass_stages(a, y1, y2, x):
    """One sample of :class:`LowPass2` (pole ``a`` per stage) from its stages (y1, y2) on
    the input x: the next (y1, y2), y2 the output. Numbers or CasADi expressions."""
    y1 = a * y1 + (1 - a) * x
    return y1, a * y2 + (1 - a) * y1


class JibCraneController:
    """The three loops of Fig. 10.30 around the feedforward drive functions.

    A :class:`~offshore_ocp.control.controller.Controller`,
    ``controller(k, {"load_x", "load_y", "load_z"}) -> u`` for :func:`servo_plant`.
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

    def __call__(self, k, measurement):
        t = k * self.period           # the feedforward's time: the loop starts at t = 0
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
        self.target = np.asarray(self.nominal.rest.r_L0, dtype=float)
        self.servo = servo_plant(self.plant, servo_bandwidth, self.limits, rate_gain, braking)
        n = self.delay / self.period
        if self.delay < 0 or abs(n - round(n)) > 1e-9 * max(1.0, n):
            raise ValueError(f"delay {self.delay} s is not a whole number of periods of {self.period} s")
        # the servos' plant in global time, stepped around the controller in Python
        self.engine = stepped_engine(self.servo, self.period, self.substeps, MEASURED, 0, (), int(round(n)),
                                     fine=True)
        self.sensitivity = drive_sensitivities(params, self.nominal_motion)
        self.frequencies = loop_frequencies(self.nominal, params)
        self.rule = rule

    @classmethod
    def from_ocp(cls, ocp, wave_scale=1.0, **options):
        """From a jib crane Ocp (``load_problem``): its crane, its limits, its sea scaled by
        ``wave_scale`` as the plant's sea (the Ocp's own sea is the nominal one)."""
        params, motion, cfg = ocp.setup.parameters, ocp.setup.motion, ocp.setup.config
        limits = options.pop("limits", None) or (limits_by_drive(cfg, params) if cfg is not None else {})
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
        res = self.simulate(ctrl, t_end, x0)
        return LoopRun(kind, res, load_error_metrics(res, self.target, windows),
                       drive_usage(res, self.limits), gains)

    def simulate(self, controller, t_end, x0):
        """The servos' plant under ``controller`` over <0, t_end> in the loop engine: a
        :class:`LoopResult` on the fine grid."""
        n = int(round(t_end / self.period))
        fixed = np.asarray(self.servo.param_values, dtype=float)
        timed = TimedController(controller)
        acc, out, wall = run_controller(self.engine, x0, fixed, np.zeros((0, n)), timed, "jib crane")
        t, X, U, y = self.engine.fine_outputs(self.servo, out, acc, fixed, np.zeros((0, n)))
        S = self.substeps
        Uf = np.vstack([np.repeat(U, S, axis=0), U[-1:]]).T
        return LoopResult(t, dict(zip(self.servo.x.names, X)), dict(zip(self.servo.u.names, Uf)), y,
                          {"wall_time_s": wall, "controller_time_s": timed.seconds, "periods": n, "substeps": S,
                           "fine_step_s": self.period / S, "period_s": self.period})


@dataclass
class LoopResult:
    """Trajectories on the fine grid ``t``: states ``x``, inputs ``u`` (held over each
    period), outputs ``y``, by name; ``stats``: wall time, controller time, periods."""

    t: np.ndarray
    x: dict
    u: dict
    y: dict
    stats: dict


class TimedController:
    """A controller whose calls are timed (``seconds``, summed)."""

    def __init__(self, controller):
        self.controller, self.seconds = controller, 0.0

    def __call__(self, k, measured):
        start = time.perf_counter()
        u = self.controller(k, measured)
        self.seconds += time.perf_counter() - start
        return u
