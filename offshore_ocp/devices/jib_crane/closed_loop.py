"""The jib crane's closed loop in the loop engine (``control/loop_engine.py``): the law's
period Function on the plant fed the vessel's motion per period, the columns of one run
(the motion, the MRU's channels, for the MPC its predictions), and a run stepped from
Python or compiled over its periods, with the outputs on the plant's fine grid as
``ocp simulate`` reports them.

The plant's time is local to each period; the measurement is the plant's states and the
MRU's reading of the six DOFs (``feedforward.SENSORS``), ``delay`` periods old.
"""
import time

import numpy as np

from ...control.loop_engine import loop_engine, run_compiled, run_stepped
from ...motion.dof_input import DofInput, interval_inputs
from .feedforward import SENSORS
from .model import PARAM_NAMES, STATE_NAMES


def delay_periods(cfg):
    return int(round(cfg.closed_loop.delay_s / cfg.closed_loop.period_s))


def periods(cfg):
    return int(round(cfg.closed_loop.duration_s / cfg.closed_loop.period_s))


def law_engine(cfg, plant, law, fine=False):
    """The :class:`~offshore_ocp.control.loop_engine.LoopEngine` of ``law`` on ``plant``;
    ``fine``: with the states at every RK4 step."""
    c = cfg.closed_loop
    return loop_engine(plant, law, c.period_s, c.substeps, STATE_NAMES, len(DofInput.names), SENSORS,
                       delay_periods(cfg), fine=fine)


def run_columns(cfg, rec, law, prediction_columns=None):
    """(plant inputs, the loop's columns) of one run on the MRU record ``rec``: the motion
    per period, the MRU's channels and, for a law with inputs, ``prediction_columns(cfg,
    rec, law)``."""
    n, o = periods(cfg), rec.offset
    inputs = interval_inputs(rec.values[o:o + n + 1], rec.rates[o:o + n + 1])
    parts = [inputs, rec.measured[0][o:o + n].T, rec.measured[1][o:o + n].T]
    if getattr(law, "n_inputs", 0):
        parts.append(prediction_columns(cfg, rec, law))
    return inputs, np.vstack(parts)


def start(plant, law, engine, inputs, columns):
    """(fixed parameters, the engine's first accumulator): the plant at rest on the first
    period's motion, the law's initial memory."""
    fixed = np.asarray(plant.param_values, float)[:len(PARAM_NAMES)]
    x0 = np.asarray(plant.rest.start_state(inputs[:, 0])).ravel()
    return fixed, engine.initial_acc(x0, law.initial_state(), fixed, columns[:, 0])


def fine_outputs(plant, X, U, fixed, inputs, period, substeps):
    """(t, outputs by name) on the fine grid: states X (nx x n S + 1), commands U (n x nu)
    held over their period, each period's plant time local to it."""
    T, S, n = float(period), int(substeps), U.shape[0]
    t = np.arange(n * S + 1) * (T / S)
    tau = np.r_[np.tile(np.arange(S) * (T / S), n), T]
    P = np.repeat(np.vstack([np.repeat(fixed.reshape(-1, 1), n, axis=1), inputs[:, :n]]), S, axis=1)
    P = np.hstack([P, P[:, -1:]])
    Uf = np.vstack([np.repeat(U, S, axis=0), U[-1:]]).T
    Y = np.asarray(plant.outputs.map(t.size)(tau.reshape(1, -1), X, Uf, P))
    return t, {name: Y[i] for i, name in enumerate(plant.output_names)}


def run_law(cfg, plant, rec, law, compiled=False, prediction_columns=None):
    """One run of ``law`` on ``plant``: (t, commands per period (n x nu), outputs on the fine
    grid by name, the law's log (rows x n), wall time of the loop). ``compiled``: the run as
    one mapaccum Function rather than stepped from Python (the same numbers)."""
    c = cfg.closed_loop
    engine = law_engine(cfg, plant, law, fine=True)
    inputs, columns = run_columns(cfg, rec, law, prediction_columns)
    fixed, acc0 = start(plant, law, engine, inputs, columns)
    begin = time.perf_counter()
    if compiled:
        ((acc, out),) = run_compiled(engine, acc0, fixed, [columns])
    else:
        acc, out = run_stepped(engine, acc0, fixed, columns)
    wall = time.perf_counter() - begin
    _, U, log, _ = engine.split(out)
    X = engine.fine_states(out, engine.x_end(acc))
    if not np.all(np.isfinite(X)):
        k = int(np.flatnonzero(~np.all(np.isfinite(X), axis=0))[0]) // c.substeps
        raise FloatingPointError(f"closed loop ({getattr(law, 'name', 'law')}) diverged at t = {k * c.period_s:.6g} s")
    t, y = fine_outputs(plant, X, U.T, fixed, inputs, c.period_s, c.substeps)
    return t, U.T, y, log, wall
