"""A sampled-data closed loop around a plant whose motion comes in as numbers per period.

The plant is a Model whose last parameters are per-period inputs (the pulley's or the
vessel's motion as Hermite data, ``motion/pulley_input.py``, ``motion/dof_input.py``) and
whose time is local to the period. Each period k:

    1. the state x_k and the period's measurements are recorded;
    2. the controller (a :class:`~offshore_ocp.control.controller.Controller`) gets the
       record of period k - delay and returns u_k;
    3. RK4 integrates the plant over ``substeps`` steps with u_k held and
       p = [fixed; inputs[:, k]].

Outputs are evaluated once at the end on the fine grid (``map``).
"""
import time

import numpy as np

from .period_step import period_step_function


def run_fed_loop(plant, inputs, controller, measure, period, substeps, delay_periods,
                 progress=False, x0=None):
    """Returns (t, X, U per period (n x nu), outputs dict on the fine grid, wall time);
    ``inputs`` (n_inputs x n) are the plant's last parameters, the others keep their
    values; the plant starts from ``x0`` (default ``plant.x0``)."""
    T, S = float(period), int(substeps)
    n = inputs.shape[1]
    step = period_step_function(plant, T, S)
    values = np.asarray(plant.param_values, dtype=float)
    fixed = values[:values.size - inputs.shape[0]]
    x = np.asarray(plant.x0 if x0 is None else x0, dtype=float).ravel().copy()
    X = np.empty((plant.nx, n * S + 1))
    U = np.empty((n, plant.nu))
    seen = []
    label = getattr(controller, "name", "controller")     # a plain function is a controller too
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=n, desc=f"closed loop ({label})", unit="step", leave=False)
    start = time.perf_counter()
    for k in range(n):
        seen.append(measure(k, x))
        u = np.asarray(controller(k, seen[max(k - delay_periods, 0)]), dtype=float).reshape(-1)
        xf, xs = step(0.0, x, u, np.r_[fixed, inputs[:, k]])
        X[:, k * S:(k + 1) * S] = np.asarray(xs)
        U[k] = u
        x = np.asarray(xf).ravel()
        if not np.all(np.isfinite(x)):
            raise FloatingPointError(f"closed loop ({label}) diverged at t = {(k + 1) * T:.6g} s")
        if bar is not None:
            bar.update(1)
    if bar is not None:
        bar.close()
    wall = time.perf_counter() - start
    X[:, -1] = x
    t = np.arange(n * S + 1) * (T / S)
    tau = np.r_[np.tile(np.arange(S) * (T / S), n), T]
    P = np.repeat(np.vstack([np.repeat(fixed.reshape(-1, 1), n, axis=1), inputs]), S, axis=1)
    P = np.hstack([P, P[:, -1:]])
    Uf = np.vstack([np.repeat(U, S, axis=0), U[-1:]]).T
    Y = np.asarray(plant.outputs.map(t.size)(tau.reshape(1, -1), X, Uf, P))
    return t, X, U, {name: Y[i] for i, name in enumerate(plant.output_names)}, wall
