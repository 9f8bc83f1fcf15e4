"""Neural-network surrogate of the pipe force on the reel (book section 10.4.1).

The document replaces the pipeline by a small artificial neural network giving the force
the pipe puts on the reel. Here: an MLP (tanh hidden layers plus a linear skip from the
inputs) trained on closed-loop runs of the lumped-mass model (:class:`ReelLay` in
:class:`ReelLoop`) to predict ``top_tension``, and a reel model (:class:`ReelSurrogate`)
with that MLP in place of the pipeline.

Features, and why: the pipe only feels the motion of its top node ``tip(psi) - delta t0``:
its displacement ``s`` along the static top tangent ``t0`` (``top_along = tip_along -
delta``) and ``n`` across it (``tip_normal``, a function of ``psi`` only). The force is a
functional of that motion's history, so the inputs are the current motion ``s``,
``s' = tip_along' - (r_R omega - v_lay)``, ``psi``, ``psi'``, ``psi''`` (these fix ``n``,
``n'``, ``n''``) and its history as first-order filter states ``z_i' = (s - z_i) / tau_i``,
``w_j' = (n - w_j) / tau_j``, fed as the high-passes ``s - z_i``, ``n - w_j`` (a fixed
linear filter bank, then a static nonlinearity: a Wiener model). All are functions of the
reel state, the time and the filter states: the surrogate is an ODE without algebraic
loop. Left out on purpose: ``omega`` (it is ``s'`` plus a function of ``psi, psi'``), and
the top's acceleration ``s''``: on passive runs the reel equation ``J omega' = r_R T - M_b
- J psi''`` makes ``T`` linear in ``s''`` and ``psi''``, so a network given ``s''`` learns
that identity instead of the pipe (fitted "pipe mass" coefficients came out negative).

Limits (``benchmarks/results/reel_surrogate.md``): the lumped pipeline has lightly damped
catenary modes of 3.6-17 s (in the wave band), quadratic drag and a stiff axial path
(``EA / L`` ~ 2.9 MN/m: 1 mm of top motion ~ 3 kN), so its tension depends on internal
pipe state that fixed filters of the top motion only approximate: even on its training
data the benchmark's fit is 9 kN RMS (held-out 4-30 kN RMS), above a 5 kN bar.

Training: standardised inputs and output, mean square error plus a small L2 on the
weights, numpy backpropagation, scipy L-BFGS-B, fixed seed; the output bias is then
shifted so that the no-wave steady state (all features zero) gives exactly ``T0`` and
stays an exact equilibrium of :class:`ReelSurrogate`.
"""
import time
from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import numpy as np
from scipy.optimize import minimize
from scipy.signal import lfilter

from ...control.loop_engine import loop_engine
from ...models.model import Model
from .drive import MEASURED, ControllerKnowledge, ReelDriveController
from .loop import ReelLoop, run_parameters
from .reel import brake_moment, drive_moment_limits, inertial_torque, tip_kinematics, vessel_motion

WEIGHTS = Path(__file__).resolve().parent / "reel_surrogate.npz"   # benchmark's fit


@dataclass(frozen=True)
class FeatureSpec:
    """Filter time constants [s] for the pipe top's along (``s``) and normal (``n``) motion."""

    along_taus: tuple = (0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0)
    normal_taus: tuple = (0.5, 1.0, 2.0, 4.0, 8.0, 16.0)

    @property
    def taus(self):
        return tuple(self.along_taus) + tuple(self.normal_taus)

    @property
    def names(self):
        return (("top_along", "top_along_rate", "psi", "psi_dot", "psi_ddot")
                + tuple(f"top_along_hp_{t:g}s" for t in self.along_taus)
                + tuple(f"tip_normal_hp_{t:g}s" for t in self.normal_taus))


def tip_normal(lay, psi):
    """Ramp tip's displacement [m] across the static top tangent (normal ``(-t0z, t0x)``)."""
    x, z, _, _ = tip_kinematics(psi, 0.0 * psi, lay.centre, lay.reel.tip_aft, lay.reel.tip_above)
    return -(x - lay.tip0[0]) * lay.t0[1] + (z - lay.tip0[1]) * lay.t0[0]


def top_motion(lay, psi, psi_dot, psi_ddot, omega, delta):
    """(s, s', n) of the pipe top: along the tangent ``tip_along - delta``, its rate, across."""
    r = lay.reel
    along, along_dot, _ = lay.tip_along(psi, psi_dot, psi_ddot)
    return along - delta, along_dot - (r.radius * omega - r.lay_speed), tip_normal(lay, psi)


def features(spec, s, s_dot, n, psi, psi_dot, psi_ddot, filters):
    """Feature list (numpy arrays or CasADi) from the top motion and the filter states."""
    na = len(spec.along_taus)
    return ([s, s_dot, psi, psi_dot, psi_ddot] + [s - filters[i] for i in range(na)]
            + [n - filters[na + j] for j in range(len(spec.normal_taus))])


def filter_history(signal, dt, tau):
    """States of ``z' = (u - z) / tau`` from ``z(0) = u(0)`` for ``u`` sampled every ``dt``
    and linear in between (exact for that first-order hold)."""
    a, u = np.exp(-dt / tau), np.asarray(signal, float)
    b = 1.0 - tau / dt * (1.0 - a)
    return lfilter([b, 1.0 - a - b], [1.0, -a], u, zi=[a * u[0]])[0]


def run_features(lay, run, spec):
    """(X, T) of one :class:`~offshore_ocp.control.reel_loop.ReelRun`: features by sample, tension [N]."""
    y, dt = run.y, float(run.t[1] - run.t[0])
    s, s_dot, n = top_motion(lay, y["psi"], y["psi_dot"], y["psi_ddot"], y["reel_speed"],
                             y["excess_payout"])
    z = [filter_history(s, dt, t) for t in spec.along_taus] + [filter_history(n, dt, t) for t in spec.normal_taus]
    X = np.column_stack(features(spec, s, s_dot, n, y["psi"], y["psi_dot"], y["psi_ddot"], z))
    return X, np.asarray(y["top_tension"], float)


KNOWLEDGE_VARIANTS = (ControllerKnowledge(), ControllerKnowledge(0.8, 1.0, 0.0),
                      ControllerKnowledge(1.2, 0.9, 0.0), ControllerKnowledge(1.0, 1.1, 0.1))


def lumped_runs(lay, cases, modes=("passive", "active", "velocity"), knowledges=KNOWLEDGE_VARIANTS,
                t_end=50.0, loop=None):
    """Closed-loop runs of the lumped model for every mode x controller knowledge x (A, T)
    case (the passive brake ignores the knowledge: run once)."""
    loop = loop or ReelLoop(lay, t_end=t_end)
    runs = []
    for mode in modes:
        for k in (knowledges[:1] if mode == "passive" else knowledges):
            runs += [(mode, k, r) for r in loop.run(mode, cases, k)]
    return runs


def tension_data(lay, runs, spec, every=1):
    """Stacked (X, T) of the runs, every ``every``-th sample."""
    parts = [run_features(lay, r, spec) for _, _, r in runs]
    return np.vstack([X[::every] for X, _ in parts]), np.concatenate([T[::every] for _, T in parts])


# ---------------------------------------------------------------------------- the MLP
def _unpack(theta, n_in, hidden):
    sizes, layers, i = [n_in, *hidden, 1], [], 0
    for a, b in zip(sizes[:-1], sizes[1:]):
        W = theta[i:i + a * b].reshape(a, b)
        layers.append((W, theta[i + a * b:i + a * b + b]))
        i += a * b + b
    return layers, theta[i:i + n_in].reshape(n_in, 1)


def loss_and_gradient(theta, U, Y, hidden, l2=0.0):
    """Half mean square error of the standardised MLP on (U, Y) plus ``l2/2 |W|^2`` and its
    gradient with respect to the flat parameter vector (backpropagation)."""
    layers, skip = _unpack(theta, U.shape[1], hidden)
    acts = [U]
    for W, c in layers[:-1]:
        acts.append(np.tanh(acts[-1] @ W + c))
    W, c = layers[-1]
    g = (acts[-1] @ W + c + U @ skip - Y) / U.shape[0]
    loss = 0.5 * U.shape[0] * np.sum(g ** 2) + 0.5 * l2 * sum(np.sum(W ** 2) for W, _ in layers)
    grads, g_skip = [], U.T @ g
    for k in range(len(layers) - 1, -1, -1):
        W, c = layers[k]
        grads.append(np.r_[(acts[k].T @ g + l2 * W).ravel(), g.sum(0)])
        if k:
            g = (g @ W.T) * (1.0 - acts[k] ** 2)
    return loss, np.concatenate(grads[::-1] + [g_skip.ravel()])


class TensionMLP:
    """``T = y_mean + y_std (MLP(u) + skip . u)``, ``u = (x - x_mean) / x_std``."""

    def __init__(self, theta, hidden, x_mean, x_std, y_mean, y_std, spec=None, info=None):
        self.theta, self.hidden = np.asarray(theta, float), tuple(int(h) for h in hidden)
        self.x_mean, self.x_std = np.asarray(x_mean, float), np.asarray(x_std, float)
        self.y_mean, self.y_std = float(y_mean), float(y_std)
        self.spec, self.info = spec or FeatureSpec(), dict(info or {})
        self.layers, self.skip = _unpack(self.theta, self.x_mean.size, self.hidden)

    @property
    def n_inputs(self):
        return self.x_mean.size

    def predict(self, X):
        """Tension [N] for the feature rows ``X`` (numpy)."""
        a = u = (np.atleast_2d(X) - self.x_mean) / self.x_std
        for W, c in self.layers[:-1]:
            a = np.tanh(a @ W + c)
        W, c = self.layers[-1]
        return self.y_mean + self.y_std * (a @ W + c + u @ self.skip).ravel()

    def expression(self, x):
        """The same as a CasADi expression of the feature column ``x`` (SX or MX)."""
        a = u = (x - ca.DM(self.x_mean)) / ca.DM(self.x_std)
        for W, c in self.layers[:-1]:
            a = ca.tanh(ca.mtimes(ca.DM(W.T), a) + ca.DM(c))
        W, c = self.layers[-1]
        return self.y_mean + self.y_std * (ca.mtimes(ca.DM(W.T), a) + float(c[0]) + ca.dot(ca.DM(self.skip), u))

    def function(self):
        """CasADi Function features -> top tension [N] (SX)."""
        x = ca.SX.sym("features", self.n_inputs)
        return ca.Function("top_tension_mlp", [x], [self.expression(x)], ["features"], ["top_tension"])

    def anchored(self, x, T):
        """Copy with the output bias shifted so that the MLP gives exactly ``T`` at ``x``."""
        theta = self.theta.copy()
        theta[theta.size - self.n_inputs - 1] -= (self.predict(x)[0] - T) / self.y_std
        return TensionMLP(theta, self.hidden, self.x_mean, self.x_std, self.y_mean, self.y_std, self.spec, self.info)

    def save(self, path):
        np.savez(path, theta=self.theta, hidden=np.array(self.hidden), x_mean=self.x_mean, x_std=self.x_std,
                 y=np.array([self.y_mean, self.y_std]), along_taus=np.array(self.spec.along_taus, float),
                 normal_taus=np.array(self.spec.normal_taus, float))

    @classmethod
    def load(cls, path):
        d = np.load(path)
        spec = FeatureSpec(tuple(d["along_taus"].tolist()), tuple(d["normal_taus"].tolist()))
        return cls(d["theta"], d["hidden"].tolist(), d["x_mean"], d["x_std"], *d["y"], spec)


def train_mlp(X, T, hidden=(32, 32), spec=None, seed=0, max_iter=3000, l2=1e-6, anchor=None):
    """Fit a :class:`TensionMLP` to features ``X`` and tensions ``T`` [N]: Glorot-scaled
    random hidden weights (``seed``), the skip and output bias started at the linear
    least-squares fit, L-BFGS-B. ``anchor = (x_ss, T_ss)``: shift the output bias so that
    the MLP gives exactly ``T_ss`` at ``x_ss``."""
    X, T = np.asarray(X, float), np.asarray(T, float)
    x_mean, x_std = X.mean(0), X.std(0)
    x_std[x_std == 0] = 1.0
    y_mean, y_std = T.mean(), T.std()
    U, Y = (X - x_mean) / x_std, ((T - y_mean) / y_std)[:, None]
    rng, sizes, parts = np.random.default_rng(seed), [U.shape[1], *hidden, 1], []
    for a, b in zip(sizes[:-1], sizes[1:]):
        parts += [rng.normal(0.0, 1.0 / np.sqrt(a), a * b), np.zeros(b)]
    parts[-2] *= 0.1
    lin, *_ = np.linalg.lstsq(np.column_stack([U, np.ones(len(U))]), Y[:, 0], rcond=None)
    parts[-1][:] = lin[-1]
    theta0 = np.concatenate(parts + [lin[:-1]])
    start = time.perf_counter()
    res = minimize(loss_and_gradient, theta0, args=(U, Y, tuple(hidden), l2), jac=True, method="L-BFGS-B",
                   options={"maxiter": int(max_iter), "maxfun": 2 * int(max_iter)})
    info = {"train_time_s": time.perf_counter() - start, "iterations": int(res.nit), "loss": float(res.fun),
            "samples": int(len(X)), "seed": int(seed), "l2": float(l2), "message": str(res.message)}
    mlp = TensionMLP(res.x, hidden, x_mean, x_std, y_mean, y_std, spec, info)
    return mlp if anchor is None else mlp.anchored(*anchor)


# ---------------------------------------------------------------------------- reel model
class ReelSurrogate:
    """Reel (rigid drum) + vessel swaying with the pipe force from a :class:`TensionMLP`:
    ``J omega' = r_R T_mlp - M_brake(omega) - M_drive - J psi''`` (see
    :mod:`~offshore_ocp.models.reel`); states theta, omega, delta and the feature filters."""

    def __init__(self, lay, mlp):
        self.lay, self.mlp, self.spec, self._loops = lay, mlp, mlp.spec, {}

    def casadi_model(self, limiter=True, moment_unit=1.0):
        """:class:`Model` with the control and parameters of ``ReelLay.casadi_model`` (same
        ``limiter`` and ``moment_unit`` meaning: 1e6 makes the control ``M_drive_MNm``)."""
        lay, r, spec, taus = self.lay, self.lay.reel, self.spec, self.spec.taus
        t, x = ca.SX.sym("t"), ca.SX.sym("x", 3 + len(taus))
        omega, delta, filters = x[1], x[2], x[3:]
        u, p = ca.SX.sym("M_drive"), ca.SX.sym("p", 5)
        M_cmd = moment_unit * u                      # the commanded drive moment [N m]
        control = "M_drive" if moment_unit == 1.0 else (
            "M_drive_MNm" if moment_unit == 1e6 else f"M_drive_per_{moment_unit:g}Nm")
        M_b, A, period, P_max, F_max = (p[i] for i in range(5))
        psi, dpsi, ddpsi = vessel_motion(t, A, period, r.ramp_s)
        s, s_dot, n = top_motion(lay, psi, dpsi, ddpsi, omega, delta)
        T = self.mlp.expression(ca.vertcat(*features(spec, s, s_dot, n, psi, dpsi, ddpsi, filters)))
        brake = brake_moment(omega, M_b, lay.slip_speed)
        lo, hi = drive_moment_limits(omega, brake, r.radius, P_max, F_max)
        M_drive = ca.fmin(ca.fmax(M_cmd, lo), hi) if limiter else M_cmd
        domega = (r.radius * T - brake - M_drive + inertial_torque(ddpsi, r.inertia)) / r.inertia
        sources = [s] * len(spec.along_taus) + [n] * len(spec.normal_taus)
        dfilters = [(src - filters[i]) / tau for i, (src, tau) in enumerate(zip(sources, taus))]
        xdot = ca.vertcat(omega, domega, r.radius * omega - r.lay_speed, *dfilters)
        outputs = {"top_tension": T, "reel_speed": omega, "payout_speed": r.radius * omega,
                   "psi": psi, "psi_dot": dpsi, "psi_ddot": ddpsi,
                   "inertial_torque": inertial_torque(ddpsi, r.inertia), "brake_moment": brake,
                   "drive_moment": M_drive, "drive_power": M_drive * omega,
                   "structure_force": (brake + M_drive) / r.radius, "drive_moment_min": lo,
                   "drive_moment_max": hi, "tip_along": s + delta, "top_along": s,
                   "top_along_rate": s_dot, "tip_normal": n, "excess_payout": delta}
        states = ["theta", "omega", "delta"] + [f"filter_along_{t:g}s" for t in spec.along_taus] \
            + [f"filter_normal_{t:g}s" for t in spec.normal_taus]
        x0 = np.r_[0.0, lay.omega0, 0.0, np.zeros(len(taus))]
        return Model("reel_surrogate", t, x, u, p, xdot, states, [control],
                     ["M_brake", "A_deg", "period_s", "power_max", "force_max"], lay.parameters(),
                     outputs=outputs, x0=x0)

    def run(self, mode, cases, knowledge=None, t_end=50.0, dt=0.02, substeps=1, threads=2, stepped=False):
        """Closed loops like :meth:`ReelLoop.run` (same controller, same sampling, compiled or
        ``stepped``) on the surrogate; returns (t, list of output dicts by case)."""
        knowledge, n = knowledge or ControllerKnowledge(), int(round(t_end / dt))
        key = (mode, knowledge, n, dt, substeps)
        model = self.casadi_model(limiter=True)
        if key not in self._loops:
            law = ReelDriveController(self.lay, mode, knowledge, None, dt)
            engine = loop_engine(model, law, dt, substeps, MEASURED, 0,
                                 delay_periods=int(round(knowledge.delay_s / dt)))
            self._loops[key] = engine, engine.run_function(n), law
        engine, F, law = self._loops[key]
        params = np.column_stack([self.lay.parameters(A, T) for A, T in cases])
        Y = run_parameters(engine, law, model.x0, params, n, threads, F, stepped)[0]
        return np.arange(n) * dt, [{k: Y[i, j] for j, k in enumerate(model.output_names)}
                                   for i in range(len(cases))]
