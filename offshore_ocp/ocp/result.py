"""The outcome of a solve or a simulation: trajectories on the integration grid plus stats."""
from dataclasses import dataclass, field

import numpy as np


@dataclass
class Result:
    """Trajectories sampled at every integration step (``t``), the objective and solver stats.

    ``x``, ``u``, ``y`` map state, control and output names to arrays over ``t``.
    ``theta`` is the decision vector of the drive representation.
    """

    objective: float
    t: np.ndarray
    x: dict
    u: dict
    y: dict
    theta: np.ndarray
    stats: dict = field(default_factory=dict)

    @property
    def success(self):
        return bool(self.stats.get("success", True))


def trajectories(ocp, xs, us, x_end, u_end):
    """Result arrays from per-step states/controls (nx x N*steps) and the final state/control."""
    model = ocp.model
    n = xs.shape[1]
    dt = ocp.interval_length / (n // ocp.intervals)
    t = np.arange(n + 1) * dt
    t[-1] = ocp.horizon
    X = np.hstack([xs, np.asarray(x_end).reshape(-1, 1)])
    U = np.hstack([us, np.asarray(u_end).reshape(-1, 1)])
    Y = np.asarray(model.outputs.map(n + 1)(t.reshape(1, -1), X, U, ocp.parameters_at(t)))
    x = {name: X[i] for i, name in enumerate(model.x.names)}
    u = {name: U[i] for i, name in enumerate(model.u.names)}
    y = {name: Y[i] for i, name in enumerate(model.output_names)}
    return t, x, u, y


def max_violation(ocp, result):
    """Largest scaled violation of any bound on the solution's integration grid."""
    worst = 0.0
    for b in ocp.bounds:
        values = np.asarray(ocp.model.function("b", b.expr).map(result.t.size)(
            result.t.reshape(1, -1), np.vstack([result.x[n] for n in ocp.x.names]),
            np.vstack([result.u[n] for n in ocp.u.names]), ocp.parameters_at(result.t))).ravel()
        v = np.maximum(np.maximum(b.lower - values, values - b.upper), 0.0).max() / b.scale
        worst = max(worst, float(v))
    return worst
