"""Quasi-static inverse kinematics of the jib crane's stabilising drives, eqs. (10.53)-(10.56).

At each sample t_i the drum angle alpha, and the element's inclinations theta (radial)
and gamma (tangential), are chosen so that the load, held at its start position r_L0,
is in static equilibrium (10.55) while the deck moves (10.57). In statics the load has
no velocity, so the hydrodynamic force F (drag) vanishes and (10.55) reads

    f1 = x_D - x_L0 = 0,
    f2 = y_D - y_L0 = 0,
    f3 = z_D - z_L0 - L_DL m g / S = 0,
    S  = c_l(alpha) (L_DL + L_D - L_0 + alpha r_B),   c_l = E A / (L_0 - alpha r_B)

with r_D = r_D(t, theta, gamma) of (10.50) and L_DL = |r_D - r_L0|. As written f3
divides by the tension S, which goes through zero (and changes sign) for a slack rope:
Newton's method started from a poor point diverges there. It is solved in the form
multiplied through by S (and divided by the constant weight m g to keep metres):

    g3 = [S (z_D - z_L0) - L_DL m g] / (m g) = 0,

which has the same roots with S > 0 and no pole. The reported residual is that of the
document's f1, f2, f3 (metres) at the solution.

Newton's method (10.56) starts each sample from the previous sample's solution and the
first sample from zeros (the drives' rest position, where the load hangs at r_L0 at
t = 0 by construction of the model). The residual and its Jacobian with respect to
(alpha, theta, gamma) are one CasADi SX Function built once per crane and motion.

:class:`IkDrives` interpolates the sampled angles with not-a-knot cubic splines
(``scipy.interpolate.CubicSpline``: the library's own :class:`offshore_ocp.drives.CubicSpline`
has only natural or clamped ends, which force a zero second or first derivative at
t = 0 and t_k, wrong for a drive that is moving there) and turns them into the
per-interval piecewise-constant accelerations the OCP's default drives take, so that
the IK drive can be simulated on the dynamic model or used to warm-start multiple shooting.
"""
import copy
from dataclasses import dataclass, field

import casadi as ca
import numpy as np
from scipy.interpolate import CubicSpline as _ScipyCubicSpline

from ..drives.fourier import fourier_series, harmonic_parameters, sample_times
from ..models.jib_crane import point_D, rest_geometry
from ..ocp.controls import HarmonicDrive, PiecewiseConstant

DRIVE_ANGLES = ("drum_angle", "theta", "gamma")
# control -> (angle, rate) of its integrator chain in the jib crane model
DRIVE_OF_CONTROL = {"drum_acceleration": ("drum_angle", "drum_speed"),
                    "theta_acceleration": ("theta", "theta_rate"),
                    "gamma_acceleration": ("gamma", "gamma_rate")}


def rope_consistent_start(model, params, motion):
    """A copy of the jib crane ``model`` whose start state also accounts for the drum.

    The model completes x(0) with the load moving with point D, v_L(0) = v_D(0): right
    while the drum is at rest, but a drive that starts paying rope in or out changes the
    rope's length at rate r_B alpha' and the load then starts with a stretch rate
    e.(v_D - v_L) + r_B alpha' != 0: a spurious axial transient (for the quasi-static
    drive of (10.57) the load starts 1.9 m/s downwards, and that transient dominates the
    goal (10.59)). Here the load's velocity along the rope also takes the rope's pay-out,

        v_L(0) = v_D(0) + r_B alpha'(0) e,   e = (r_D - r_L) / |r_D - r_L|,

    so the rope starts at zero stretch rate (unchanged for an idle drum). The model
    itself is not modified.
    """
    t = ca.SX.sym("t")
    x0 = ca.SX.sym("x0", model.nx)
    ix = model.x.index
    theta, gamma = x0[ix("theta")], x0[ix("gamma")]
    r_D = point_D(params, motion, t, theta, gamma)
    v_D = (ca.jacobian(r_D, t) + ca.jacobian(r_D, theta) * x0[ix("theta_rate")]
           + ca.jacobian(r_D, gamma) * x0[ix("gamma_rate")])
    r_L = ca.vertcat(x0[ix("load_x")], x0[ix("load_y")], x0[ix("load_z")])
    e = (r_D - r_L) / ca.norm_2(r_D - r_L)
    v_L = ca.substitute(v_D + params.drum_radius * x0[ix("drum_speed")] * e, t, 0.0)
    names = ("load_vx", "load_vy", "load_vz")
    out = [x0[i] for i in range(model.nx)]
    for k, n in enumerate(names):
        out[ix(n)] = v_L[k]
    fn = ca.Function("complete_initial_rope", [x0], [ca.vertcat(*out)])
    new = copy.copy(model)
    new.complete_initial = (fn, names)
    new.info = dict(model.info, start="rope_consistent")
    return new


class InverseKinematicsError(RuntimeError):
    """Newton's method did not converge at a sample of the quasi-static problem."""


def ik_functions(params, motion):
    """CasADi Functions of the quasi-static problem for one crane and one deck motion.

    ``residual(t, q) -> (g, J, f, S)``: g the Newton system (f1, f2, g3), J = dg/dq,
    f the document's (f1, f2, f3) and S the static rope tension, q = (alpha, theta, gamma).
    ``rate(t, q) -> dq/dt`` on the solution branch (implicit function theorem, -J^-1 dg/dt).
    """
    _, r_L0, L0, _, _ = rest_geometry(params, motion)
    t = ca.SX.sym("t")
    q = ca.SX.sym("q", 3)
    alpha, theta, gamma = q[0], q[1], q[2]
    r_D = point_D(params, motion, t, theta, gamma)
    span = r_D - ca.DM(r_L0)
    L_DL = ca.norm_2(span)
    r_B = params.drum_radius
    c_l = params.rope_EA / (L0 - alpha * r_B)
    S = c_l * (L_DL + params.element_length - L0 + alpha * r_B)
    weight = params.load_mass * params.gravity
    g = ca.vertcat(span[0], span[1], (S * span[2] - L_DL * weight) / weight)
    f = ca.vertcat(span[0], span[1], span[2] - L_DL * weight / S)
    J = ca.jacobian(g, q)
    residual = ca.Function("ik_residual", [t, q], [g, J, f, S], ["t", "q"], ["g", "J", "f", "S"])
    rate = ca.Function("ik_rate", [t, q], [-ca.solve(J, ca.jacobian(g, t))], ["t", "q"], ["qdot"])
    return residual, rate, r_L0


def quasi_static_drives(params, motion, times, tol=1e-10, max_iterations=30, start=None,
                        functions=None):
    """Solve (10.55) at every sample time by Newton's method (10.56).

    Returns a dict with ``t``, ``drum_angle``, ``theta``, ``gamma`` (rad, arrays over t),
    ``drum_speed``, ``theta_rate``, ``gamma_rate`` (exact rates on the solution branch,
    from the implicit function theorem), ``tension`` (static rope force, N),
    ``newton_iterations`` (per sample), ``residual`` (max |f_i| per sample, m) and
    ``r_L0``. Raises :class:`InverseKinematicsError` when Newton fails at a sample.

    ``tol``: stop when max |f_i| is below it (m). The floor set by rounding is about
    1e-11 m: the rope stretch (mm) is a difference of lengths of about 30 m.
    ``start``: q at the first sample (default zeros, the drives' rest position).
    """
    times = np.asarray(times, dtype=float).reshape(-1)
    if times.size == 0:
        raise ValueError("need at least one sample time")
    residual_f, rate_f, r_L0 = functions or ik_functions(params, motion)
    q = np.zeros(3) if start is None else np.asarray(start, dtype=float).reshape(3).copy()
    Q = np.zeros((times.size, 3))
    rates = np.zeros((times.size, 3))
    tension = np.zeros(times.size)
    iterations = np.zeros(times.size, dtype=int)
    residual = np.zeros(times.size)
    for i, t in enumerate(times):
        for it in range(max_iterations + 1):
            g, J, f, S = (np.asarray(v) for v in residual_f(t, q))
            g, f, S = g.ravel(), f.ravel(), float(S.ravel()[0])
            res = float(np.max(np.abs(f))) if S > 0 else np.inf
            if not np.all(np.isfinite(g)) or not np.all(np.isfinite(J)):
                raise InverseKinematicsError(
                    f"quasi-static IK: non-finite residual at t = {t:.6g} s after {it} Newton "
                    f"iterations (q = {q.tolist()})")
            if it == max_iterations:
                raise InverseKinematicsError(
                    f"quasi-static IK: Newton did not converge at t = {t:.6g} s in "
                    f"{max_iterations} iterations (residual {res:.3g} m, q = {q.tolist()}); "
                    f"use a finer sampling so the previous solution is a closer start")
            if res < tol:
                break
            try:
                q = q - np.linalg.solve(J, g)
            except np.linalg.LinAlgError:
                raise InverseKinematicsError(
                    f"quasi-static IK: singular Jacobian at t = {t:.6g} s (q = {q.tolist()})") from None
        Q[i] = q
        iterations[i] = it
        residual[i] = res
        tension[i] = S
        rates[i] = np.asarray(rate_f(t, q)).ravel()
    return {"t": times, "drum_angle": Q[:, 0], "theta": Q[:, 1], "gamma": Q[:, 2],
            "drum_speed": rates[:, 0], "theta_rate": rates[:, 1], "gamma_rate": rates[:, 2],
            "tension": tension, "newton_iterations": iterations, "residual": residual,
            "r_L0": np.asarray(r_L0)}


@dataclass
class IkDrives:
    """The quasi-static drive functions alpha(t), theta(t), gamma(t) as cubic splines.

    Build with :meth:`solve`; ``samples`` is the dict of :func:`quasi_static_drives`.
    Splines are ``scipy.interpolate.CubicSpline`` with not-a-knot ends.
    """

    samples: dict
    splines: dict = field(default_factory=dict)

    def __post_init__(self):
        t = self.samples["t"]
        if t.size < 4:
            raise ValueError("a cubic spline of the IK drives needs at least 4 samples")
        self.splines = {name: _ScipyCubicSpline(t, self.samples[name], bc_type="not-a-knot")
                        for name in DRIVE_ANGLES}

    @classmethod
    def solve(cls, params, motion, horizon, dt=0.025, **newton_options):
        """IK on the uniform grid t_i = i dt over <0, horizon> (10.53), then splines."""
        p = int(round(horizon / dt))
        times = np.linspace(0.0, float(horizon), p + 1)
        return cls(quasi_static_drives(params, motion, times, **newton_options))

    @property
    def t(self):
        return self.samples["t"]

    @property
    def horizon(self):
        return float(self.samples["t"][-1])

    def angle(self, name, t):
        return self.splines[name](t)

    def rate(self, name, t):
        return self.splines[name](t, 1)

    def acceleration(self, name, t):
        return self.splines[name](t, 2)

    def initial_state(self):
        """Angles and rates of the three drives at t = 0, by state name (for ``ocp.initial_state``)."""
        out = {}
        for angle, rate in DRIVE_OF_CONTROL.values():
            out[angle] = float(self.angle(angle, 0.0))
            out[rate] = float(self.rate(angle, 0.0))
        return out

    def piecewise_constant(self, ocp):
        """Decision vector for the OCP's piecewise-constant drives (control-major, as
        ``ocp.decision_layout()``): on interval k the mean spline acceleration
        (rate(t_{k+1}) - rate(t_k)) / h, so the simulated rates meet the spline's at
        every grid node. Controls other than the three drives' accelerations get 0."""
        grid = ocp.grid
        if grid[-1] > self.horizon * (1 + 1e-12) + 1e-12:
            raise ValueError(f"the IK drives cover {self.horizon} s, the OCP {grid[-1]} s")
        h = np.diff(grid)
        parts = []
        for control, par, sl in ocp.decision_layout():
            if not isinstance(par, PiecewiseConstant):
                raise ValueError(f"control {control!r} is not piecewise constant")
            if control in DRIVE_OF_CONTROL:
                r = self.rate(DRIVE_OF_CONTROL[control][0], grid)
                parts.append(np.diff(r) / h)
            else:
                parts.append(np.zeros(par.n_decisions))
        return np.concatenate(parts)

    def warm_start(self, ocp):
        """Set ``ocp``'s initial drive angles and rates from the splines at t = 0 and return
        the piecewise-constant decision vector: ``ocp.simulate(theta)`` then simulates the
        IK drive, and ``ocp.solve('ipopt', initial_guess=theta)`` starts multiple shooting
        from it (its state guess is the simulation of theta)."""
        ocp.initial_state(self.initial_state(), free=tuple(ocp.free_initial))
        return self.piecewise_constant(ocp)

    def simulate(self, ocp):
        """Simulate the IK drive on ``ocp`` (sets its initial drive state, see :meth:`warm_start`)."""
        return ocp.simulate(self.warm_start(ocp))

    def summary(self):
        s = self.samples
        return {"samples": int(s["t"].size), "dt": float(s["t"][1] - s["t"][0]),
                "newton_iterations_max": int(s["newton_iterations"].max()),
                "newton_iterations_total": int(s["newton_iterations"].sum()),
                "residual_max_m": float(s["residual"].max())}


# ---- initial approximations: IK drives -> Fourier series -> pseudo-harmonic drives (10.60) ----
def base_frequency(motion):
    """The lowest angular frequency of the deck motion (rad/s), omega = 2 pi / T of (10.67)."""
    omegas = [w for name in ("surge", "sway", "heave", "roll", "pitch", "yaw")
              for a, w in zip(getattr(motion, name).amplitudes, getattr(motion, name).omegas)
              if a != 0.0 and w > 0.0]
    if not omegas:
        raise ValueError("the deck does not move: no base frequency")
    return float(min(omegas))


def fourier_fits(params, motion, harmonics, samples=512, omega=None, functions=None):
    """Fourier analysis (10.67)-(10.70) of the quasi-static drives over one period T = 2 pi / omega.

    The IK (10.55) is solved at the N sample times i T / N themselves (no interpolation).
    ``harmonics``: one number for all drives or a dict by angle name. Returns
    ``{angle: {"x0", "amplitudes", "phases", "X"}}`` for drum_angle, theta, gamma, with X
    the pseudo-harmonic vector [A_0, A_1, w_1, phi_1, ...] and ``"omega"``, ``"ik"`` (the samples).
    """
    omega = base_frequency(motion) if omega is None else float(omega)
    times = sample_times(2.0 * np.pi / omega, samples)
    ik = quasi_static_drives(params, motion, times, functions=functions)
    out = {"omega": omega, "ik": ik}
    for name in DRIVE_ANGLES:
        n = harmonics[name] if isinstance(harmonics, dict) else harmonics
        x0, A, ph = fourier_series(ik[name], n)
        out[name] = {"x0": x0, "amplitudes": A, "phases": ph, "X": harmonic_parameters(x0, A, ph, omega)}
    return out


class FittedHarmonicDrive(HarmonicDrive):
    """A :class:`HarmonicDrive` started from a Fourier fit, with Nelder-Mead simplex steps
    scaled to that fit (``step_scales``, one per decision) instead of the generic ones
    (0.5 rad in every phase, 5 % in every frequency, one amplitude scale for all harmonics),
    which are far larger than the corrections a good initial approximation needs."""

    def __init__(self, *args, step_scales=None, **kwargs):
        super().__init__(*args, **kwargs)
        self._steps = None if step_scales is None else np.asarray(step_scales, dtype=float).reshape(-1)
        if self._steps is not None and self._steps.size != self.n_decisions:
            raise ValueError(f"step_scales needs {self.n_decisions} values")

    def scales(self):
        return super().scales() if self._steps is None else self._steps.copy()


def harmonic_box(X, horizon, omega, amplitude_factor=2.0, amplitude_margin=0.01,
                 frequency_fraction=0.1, phase_range=np.pi / 2):
    """Bounds (10.66) around a fitted pseudo-harmonic vector X = [A_0, A_1, w_1, phi_1, ...].

    - A_v in [0, amplitude_factor A_v + m], m = amplitude_margin x the drive's largest
      amplitude (a harmonic the fit found tiny may still grow; a negative amplitude only
      duplicates a phase shift of pi);
    - w_v within +-frequency_fraction of w_v, but never more than 0.45 omega away, so the
      bands of neighbouring harmonics (spaced omega) do not overlap;
    - phi_v within +-phase_range of phi_v;
    - A_0 within +-(amplitude_margin x the largest amplitude + 0.1 x the sum of the amplitudes).
    """
    X = np.asarray(X, dtype=float)
    A = X[1::3]
    big = float(A.max()) if A.size else 1.0
    m = amplitude_margin * big
    lo, hi = [X[0] - m - 0.1 * A.sum()], [X[0] + m + 0.1 * A.sum()]
    for v in range(A.size):
        a, w, ph = X[1 + 3 * v: 4 + 3 * v]
        dw = min(frequency_fraction * w, 0.45 * omega)
        lo += [0.0, w - dw, ph - phase_range]
        hi += [amplitude_factor * a + m, w + dw, ph + phase_range]
    return np.array(lo), np.array(hi)


def harmonic_steps(X, horizon, relative=0.05):
    """Initial simplex steps for a fitted X: relative x each amplitude (A_0: x the largest),
    ``relative`` rad in each phase, and relative / horizon in each frequency (the phase
    drift that accumulates over the horizon is then about ``relative`` rad)."""
    X = np.asarray(X, dtype=float)
    A = X[1::3]
    big = float(A.max()) if A.size else 1.0
    steps = [relative * big]
    for a in A:
        steps += [relative * max(a, 1e-3 * big), relative / float(horizon), relative]
    return np.array(steps)


def set_harmonic_drives(ocp, fits, bounds="box", simplex="fitted", relative_step=0.05, **box):
    """Represent the three drives of ``ocp`` by pseudo-harmonic functions (10.60) started from
    ``fits`` (:func:`fourier_fits`); A_0 is a decision (anchor=None: the Fourier mean is the
    constant term) and the drives give the chains' initial angles and rates. Returns theta0.

    ``bounds``: "box" (:func:`harmonic_box`, with ``**box`` its options) or None (the drive's
    defaults); ``simplex``: "fitted" (:func:`harmonic_steps`) or "generic" (HarmonicDrive's own).
    """
    omega = fits["omega"]
    theta0 = []
    for control, (angle, _) in DRIVE_OF_CONTROL.items():
        X = fits[angle]["X"]
        n = (X.size - 1) // 3
        kwargs = dict(order=2, omegas=list(X[2::3]), anchor=None,
                      amplitude_guess=float(X[1::3].max()),
                      amplitude_scale=0.01 * float(X[1::3].max()))
        if bounds == "box":
            kwargs["bounds"] = harmonic_box(X, ocp.horizon, omega, **box)
        elif bounds is not None:
            raise ValueError(f"bounds {bounds!r}: expected 'box' or None")
        if simplex == "fitted":
            kwargs["step_scales"] = harmonic_steps(X, ocp.horizon, relative_step)
        elif simplex != "generic":
            raise ValueError(f"simplex {simplex!r}: expected 'fitted' or 'generic'")
        ocp.set_drive(control, FittedHarmonicDrive(n, ocp.intervals, **kwargs))
        theta0.append(X)
    ocp.initial_state(free=tuple(n for pair in DRIVE_OF_CONTROL.values() for n in pair))
    return np.concatenate(theta0)
