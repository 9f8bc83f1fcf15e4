"""The jib crane's closed loop in the loop engine (``control/loop_engine.py``): the period
Function on the plant fed the vessel's motion per period, the columns of one run (the
motion, the MRU's channels, a law's inputs), and a run with the outputs on the plant's fine
grid as ``ocp simulate`` reports them.

A law in CasADi operations (the idle drives, the feedforward + PID, a replayed drive, the
MPC's real-time iteration) runs stepped from Python or compiled over its periods, the same
numbers either way; a controller in Python (the MPC with its solver timed and read after
every step) is called between the engine's periods (``control/stepped_loop.py``).

The plant's time is local to each period; the measurement is the plant's states and the
MRU's reading of the six DOFs (``feedforward.SENSORS``), ``delay`` periods old.
"""
import time

import numpy as np

from ...control.loop_engine import loop_engine, run_compiled, run_stepped
from ...control.stepped_loop import run_controller, stepped_engine
from ...motion.dof_input import DofInput, interval_inputs
from .feedforward import SENSORS
from .model import PARAM_NAMES, STATE_NAMES


def delay_periods(cfg):
    return int(round(cfg.closed_loop.delay_s / cfg.closed_loop.period_s))


def periods(cfg):
    return int(round(cfg.closed_loop.duration_s / cfg.closed_loop.period_s))


def law_engine(cfg, plant, law=None, fine=False):
    """The :class:`~offshore_ocp.control.loop_engine.LoopEngine` of ``law`` on ``plant`` (no
    law: the engine stepped around a controller in Python); ``fine``: with the states at
    every RK4 step."""
    c = cfg.closed_loop
    args = (c.period_s, c.substeps, STATE_NAMES, len(DofInput.names), SENSORS, delay_periods(cfg))
    return stepped_engine(plant, *args, fine=fine) if law is None else loop_engine(plant, law, *args, fine=fine)


def run_columns(cfg, rec, law_columns=None):
    """(plant inputs, the loop's columns) of one run on the MRU record ``rec``: the motion
    per period, the MRU's channels and the law's inputs ``law_columns`` (rows x periods)."""
    n, o = periods(cfg), rec.offset
    inputs = interval_inputs(rec.values[o:o + n + 1], rec.rates[o:o + n + 1])
    parts = [inputs, rec.measured[0][o:o + n].T, rec.measured[1][o:o + n].T]
    return inputs, np.vstack(parts + ([] if law_columns is None else [law_columns]))


def start(plant, inputs):
    """(fixed parameters, start state): the plant at rest on the first period's motion."""
    fixed = np.asarray(plant.param_values, float)[:len(PARAM_NAMES)]
    return fixed, np.asarray(plant.rest.start_state(inputs[:, 0])).ravel()


def run(cfg, plant, rec, controller, compiled=False, law_columns=None, progress=False):
    """One run on ``plant``: (t, commands per period (n x nu), outputs on the fine grid by
    name, the law's log (rows x n), wall time of the loop). ``controller``: a law (it has
    ``step``; ``law_columns`` its inputs per period; ``compiled``: the run as one mapaccum
    Function rather than stepped from Python) or a Python controller ``(k, measured) -> u``."""
    is_law = hasattr(controller, "step")
    engine = law_engine(cfg, plant, controller if is_law else None, fine=True)
    inputs, columns = run_columns(cfg, rec, law_columns)
    fixed, x0 = start(plant, inputs)
    name = getattr(controller, "name", "controller")
    if is_law:
        acc0 = engine.initial_acc(x0, controller.initial_state(), fixed, columns[:, 0])
        begin = time.perf_counter()
        if compiled:
            ((acc, out),) = run_compiled(engine, acc0, fixed, [columns])
        else:
            acc, out = run_stepped(engine, acc0, fixed, columns)
        wall = time.perf_counter() - begin
    else:
        acc, out, wall = run_controller(engine, x0, fixed, columns, controller, name, progress)
    _, _, log, _ = engine.split(out)
    t, X, U, y = engine.fine_outputs(plant, out, acc, fixed, inputs)
    bad = np.flatnonzero(~np.all(np.isfinite(X), axis=0))
    if bad.size:                               # a law's run (a stepped controller stops there)
        raise FloatingPointError(f"closed loop ({name}) diverged at t = {t[bad[0]]:.6g} s")
    return t, U, y, log, wall

