"""The loop engine stepped from Python around a controller that is not a CasADi Function: a
full NLP solved per period (``sqp``, ``ipopt``, ``fatrop``), a wall-clock budget
(``max_step_ms``), a solver whose statistics are read after every step.

The plant's side is the engine's own graph (``control/loop_engine.py``): its period
Function with the command as the law's input
(:class:`~offshore_ocp.control.command_laws.GivenCommand`), so the measurement, the delay
buffer, the RK4 substeps and the outputs are those a compiled run evaluates. Per period k:

    1. ``engine.seen`` gives the measurement the controller sees, that of period k - delay
       (the first one while the buffer fills), as a dict by name;
    2. the controller, ``controller(k, measured) -> u_k`` (a
       :class:`~offshore_ocp.control.controller.Controller`), answers in Python;
    3. ``engine.step`` runs the period with u_k held.

Use::

    engine = stepped_engine(model, period, substeps, measured, n_inputs, sensor_names,
                            delay_periods, fine=True)
    acc_end, out, wall_s = run_controller(engine, x0, fixed, columns, controller)
    Y, U, LOG, X = engine.split(out)                  # at the samples t_k
    t, X, U, y = engine.fine_outputs(model, out, acc_end, fixed, columns[:n_inputs])

``columns``: one column per period of [the plant's inputs (``n_inputs`` rows: its motion),
the sensor channels (``sensor_names``)], as a compiled run's without the law's rows;
``fixed``: the plant's other parameters. ``run_controller`` raises FloatingPointError
naming the time at which the plant's state stopped being finite.
"""
import time

import casadi as ca
import numpy as np

from .command_laws import GivenCommand
from .loop_engine import loop_engine


def stepped_engine(model, period, substeps, measured, n_inputs, sensor_names=(), delay_periods=0, fine=False):
    """The :class:`~offshore_ocp.control.loop_engine.LoopEngine` whose law is the command
    given per period (module docstring)."""
    return loop_engine(model, GivenCommand(model.nu), period, substeps, measured, n_inputs, sensor_names,
                       delay_periods, fine)


def run_controller(engine, x0, fixed, columns, controller, label=None, progress=False):
    """The run of ``controller`` on a :func:`stepped_engine`: (acc_end, out, wall time s)."""
    nu, nx = engine.nu, engine.nx
    label = label or getattr(controller, "name", "controller")
    columns = np.asarray(columns, float)
    pad = np.zeros(nu)
    fixed = ca.DM(np.asarray(fixed, float))
    acc = ca.DM(engine.initial_acc(x0, [], fixed, np.r_[columns[:, 0], pad]))
    bar = _bar(progress, columns.shape[1], label)
    outs = []
    start = time.perf_counter()
    for k in range(columns.shape[1]):
        column = np.r_[columns[:, k], pad]
        seen = np.asarray(engine.seen(acc, fixed, column)).ravel()
        u = np.asarray(controller(k, dict(zip(engine.names, seen.tolist()))), dtype=float).reshape(-1)
        if u.size != nu:
            raise ValueError(f"the controller returned {u.size} inputs, the model takes {nu}")
        column[-nu:] = u
        acc, out = engine.step(acc, fixed, column)
        outs.append(np.asarray(out).ravel())
        if not np.all(np.isfinite(np.asarray(acc[1:1 + nx]))):
            raise FloatingPointError(f"closed loop ({label}) diverged at t = {(k + 1) * engine.period:.6g} s")
        if bar is not None:
            bar.update(1)
    wall = time.perf_counter() - start
    if bar is not None:
        bar.close()
    return np.asarray(acc).ravel(), np.column_stack(outs), wall


def _bar(progress, n, label):
    if not progress:
        return None
    from tqdm import tqdm
    return tqdm(total=n, desc=f"closed loop ({label})", unit="step", leave=False)
