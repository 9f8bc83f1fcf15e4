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

:class:`IkDriveFunctions` interpolates the sampled angles with not-a-knot cubic splines
(``scipy.interpolate.CubicSpline``: the library's own :class:`offshore_ocp.drive_functions.CubicSpline`
has only natural or clamped ends, which force a zero second or first derivative at
t = 0 and t_k, wrong for a drive that is moving there) and turns them into the
per-interval piecewise-constant accelerations the OCP's default drive functions take, so that
the IK drive can be simulated on the dynamic model or used to warm-start multiple shooting.
The document's own start from these drive functions, their Fourier fits and Nelder-Mead on
pseudo-harmonic drive functions, is ``ik_fourier.py``.
"""
import copy
import time
from contextlib import contextmanager
from dataclasses import dataclass, field

import casadi as ca
import numpy as np
from scipy.interpolate import CubicSpline as _ScipyCubicSpline

from ...motion.pulley_input import motion_inputs
from ...ocp.controls import PiecewiseConstant
from .model import point_D, rest_geometry

DRIVE_ANGLES = ("drum_angle", "theta", "gamma")
# control -> (angle, rate) of its integrator chain in the jib crane model
DRIVE_OF_CONTROL = {"drum_acceleration": ("drum_angle", "drum_speed"),
                    "theta_acceleration": ("theta", "theta_rate"),
                    "gamma_acceleration": ("gamma", "gamma_rate")}


class InverseKinematicsError(RuntimeError):
    """Newton's method did not converge at a sample of the quasi-static problem."""


def ik_functions(params, motion):
    """CasADi Functions of the quasi-static problem for one crane and one deck motion.

    ``residual(t, q) -> (g, J, f, S)``: g the Newton system (f1, f2, g3), J = dg/dq,
    f the document's (f1, f2, f3) and S the static rope tension, q = (alpha, theta, gamma).
    ``rate(t, q) -> dq/dt`` on the solution branch (implicit function theorem, -J^-1 dg/dt).
    For a motion given as inputs (:class:`~offshore_ocp.motion.dof_input.DofInput`) both
    take the inputs as a third argument.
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
    symbols, _ = motion_inputs(motion)
    args, names = [t, q, *symbols], ["t", "q"] + ["inputs"] * len(symbols)
    residual = ca.Function("ik_residual", args, [g, J, f, S], names, ["g", "J", "f", "S"])
    rate = ca.Function("ik_rate", args, [-ca.solve(J, ca.jacobian(g, t))], names, ["qdot"])
    return residual, rate, r_L0


def quasi_static_drive_functions(params, motion, times, tol=1e-10, max_iterations=30, start=None,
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
class IkDriveFunctions:
    """The quasi-static drive functions alpha(t), theta(t), gamma(t) as cubic splines.

    Build with :meth:`solve`; ``samples`` is the dict of :func:`quasi_static_drive_functions`.
    Splines are ``scipy.interpolate.CubicSpline`` with not-a-knot ends.
    """

    samples: dict
    splines: dict = field(default_factory=dict)

    def __post_init__(self):
        t = self.samples["t"]
        if t.size < 4:
            raise ValueError("a cubic spline of the IK drive functions needs at least 4 samples")
        self.splines = {name: _ScipyCubicSpline(t, self.samples[name], bc_type="not-a-knot")
                        for name in DRIVE_ANGLES}

    @classmethod
    def solve(cls, params, motion, horizon, dt=0.025, **newton_options):
        """IK on the uniform grid t_i = i dt over <0, horizon> (10.53), then splines."""
        p = int(round(horizon / dt))
        times = np.linspace(0.0, float(horizon), p + 1)
        return cls(quasi_static_drive_functions(params, motion, times, **newton_options))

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
        ``ocp.decision_layout()``): on interval k the acceleration (rate(t_{k+1}) - r_k) / h,
        r_k the spline's rate at t_k and r_0 the OCP's start value of the chain's rate
        (``ocp.x0``), so the simulated rates meet the spline's at every grid node t_1 .. t_N.
        With the start rates set from the spline (:meth:`warm_start`) that is the mean spline
        acceleration on each interval; with drives that must start at rest the first interval
        spins them up. Controls other than the three drives' accelerations get 0."""
        grid = ocp.grid
        if grid[-1] > self.horizon * (1 + 1e-12) + 1e-12:
            raise ValueError(f"the IK drive functions cover {self.horizon} s, the OCP {grid[-1]} s")
        h = np.diff(grid)
        parts = []
        for control, par, _ in ocp.decision_layout():
            if not isinstance(par, PiecewiseConstant):
                raise ValueError(f"control {control!r} is not piecewise constant")
            if control in DRIVE_OF_CONTROL:
                angle, rate = DRIVE_OF_CONTROL[control]
                r = self.rate(angle, grid)
                r[0] = ocp.x0[ocp.x.index(rate)]
                parts.append(np.diff(r) / h)
            else:
                parts.append(np.zeros(par.n_decisions))
        return np.concatenate(parts)

    def warm_start(self, ocp):
        """Set ``ocp``'s start values of the drive angles and rates from the splines at t = 0
        (``ocp.initial_state``; which states are free is kept) and return the
        piecewise-constant decision vector (:meth:`piecewise_constant`): ``ocp.simulate(theta)``
        then simulates the IK drive, and ``ocp.solve('ipopt', initial_guess=theta)`` starts
        multiple shooting from it (its state guess is the simulation of theta from ``ocp.x0``).
        Note that later simulations of ``ocp`` (an idle reference) start from these rates too."""
        ocp.initial_state(self.initial_state(), free=tuple(ocp.free_initial))
        return self.piecewise_constant(ocp)

    def simulate(self, ocp):
        """Simulate the IK drive on ``ocp`` (sets its start drive state, see :meth:`warm_start`)."""
        return ocp.simulate(self.warm_start(ocp))

    def summary(self):
        s = self.samples
        return {"samples": int(s["t"].size), "dt": float(s["t"][1] - s["t"][0]),
                "newton_iterations_max": int(s["newton_iterations"].max()),
                "newton_iterations_total": int(s["newton_iterations"].sum()),
                "residual_max_m": float(s["residual"].max())}


# ---- entry points for the jib-crane device ---------------------------------------------------
def crane_setup(ocp):
    """(JibCraneParameters, motion) of a jib-crane Ocp; ValueError when it has none."""
    try:
        return ocp.setup.parameters, ocp.setup.motion
    except AttributeError:
        raise ValueError("the Ocp's setup needs parameters (JibCraneParameters) and motion "
                         "(VesselMotion), as the jib crane's build sets them") from None


def ik_drive_functions(ocp, dt=0.025):
    """The quasi-static drive functions over the OCP's horizon (cached in ``ocp.setup.ik_drive_functions``);
    samples every min(dt, interval length) s."""
    cached = ocp.setup.ik_drive_functions
    if cached is not None and cached.horizon >= ocp.horizon * (1 - 1e-12):
        return cached
    params, motion = crane_setup(ocp)
    t0 = time.perf_counter()
    ik = IkDriveFunctions.solve(params, motion, ocp.horizon, dt=min(float(dt), ocp.interval_length))
    ik.solve_time_s = time.perf_counter() - t0
    ocp.setup.ik_drive_functions = ik
    return ik


def ik_warm_start(ocp, set_start=False):
    """Piecewise-constant decision vector of the IK drive functions, for ``ocp.solve('ipopt',
    initial_guess=...)`` (multiple shooting takes its state guess from simulating it from
    ``ocp.x0``).

    ``set_start=False`` (default) leaves ``ocp`` unchanged: the guess starts from ``ocp.x0``
    (drives at rest), so its first interval spins the drives up to the IK rates
    (:meth:`IkDriveFunctions.piecewise_constant`) -- a poor guess when the drive limits forbid that
    spin-up. ``set_start=True`` also writes the IK's start angles and rates into the
    entries of ``ocp.x0`` the OCP leaves free (guesses there; fixed entries are kept), so no
    spin-up is needed; later simulations of ``ocp`` (an idle reference) then start from those
    rates too -- use :func:`ik_start` to have them restored.
    """
    ik = ik_drive_functions(ocp)
    if set_start:
        values = {k: v for k, v in ik.initial_state().items() if k in ocp.free_initial}
        ocp.initial_state(values, free=tuple(ocp.free_initial))
    return ik.piecewise_constant(ocp)


@contextmanager
def ik_start(ocp):
    """``with ik_start(ocp) as guess: result = ocp.solve('ipopt', initial_guess=guess)``:
    the IK warm start with the free start values set (``ik_warm_start(ocp, set_start=True)``),
    and ``ocp.x0`` restored on exit."""
    saved = ocp.x0.copy()
    try:
        yield ik_warm_start(ocp, set_start=True)
    finally:
        ocp.x0 = saved


def simulate_ik(ocp):
    """The IK drive functions simulated on the dynamic model from their own start (the splines'
    angles and rates at t = 0). Runs on a copy: ``ocp`` itself (its x0, drives) is not changed."""
    ik = ik_drive_functions(ocp)
    sim = copy.copy(ocp)
    sim.x0 = ocp.x0.copy()
    sim.free_initial = set(ocp.free_initial)
    sim.drive_functions = dict(ocp.drive_functions)
    t0 = time.perf_counter()
    result = ik.simulate(sim)
    result.stats.update({"method": "ik", "solver": "quasi-static inverse kinematics (10.53)-(10.56)",
                         "success": True, "status": "simulated",
                         "iterations": int(ik.samples["newton_iterations"].sum()),
                         "build_time_s": float(getattr(ik, "solve_time_s", 0.0)),
                         "solve_time_s": time.perf_counter() - t0,
                         "initial_drive_state": ik.initial_state(), **ik.summary()})
    return result
