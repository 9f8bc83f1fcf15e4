"""Closed-loop runs of the reel-lay model: passive brake, active drive, speed PID.

Each controller mode is one period Function of the loop engine
(:mod:`~offshore_ocp.control.loop_engine`: the drive law on the delayed measurement, then
the plant's RK4 substeps), compiled over the run (``mapaccum``) and evaluated for many sea
cases at once (``map`` over threads): the Fig. 10.38 sweep is two calls. The same Function
stepped from Python gives the same numbers (``stepped=True``). The plant is in global time
and the sea case lives in its parameters, one column per case. Plant errors are not needed
here (the plant is the true model); the controller's wrong knowledge lives in
:class:`~.drive.ControllerKnowledge`.
"""
import math
import time
from dataclasses import dataclass

import numpy as np

from ...control.loop_engine import loop_engine, run_compiled, run_stepped
from .drive import MEASURED, ControllerKnowledge, ReelDriveController
from .metrics import reel_metrics


def stable_substeps(lay, period, safety=1.0):
    """RK4 steps per controller period so that ``h w_max <= safety`` (w_max the highest
    axial frequency of one pipe segment between two node masses, 2 sqrt(k / m_node))."""
    pipe = lay.pipe
    m_node = pipe.cfg.pipe.mass_per_length * pipe.l0
    w_max = 2.0 * math.sqrt(pipe.k / m_node)
    return max(1, math.ceil(period * w_max / safety))


def run_parameters(engine, law, x0, params, n, threads=1, function=None, stepped=False):
    """(Y, U, LOG, X), each (cases, rows, periods) at the sample instants, of ``law``'s loop
    ``engine`` over ``n`` periods from ``x0`` for each plant parameter column of ``params``
    (np x cases): compiled (``function``, the engine's run Function, when it is kept) or,
    with ``stepped``, period by period from Python."""
    params = np.atleast_2d(np.asarray(params, float))
    columns = [np.zeros((0, int(n)))] * params.shape[1]
    acc0 = np.column_stack([engine.initial_acc(x0, law.initial_state(), p, np.zeros(0)) for p in params.T])
    if stepped:
        runs = [run_stepped(engine, a, p, c) for a, p, c in zip(acc0.T, params.T, columns)]
    else:
        runs = run_compiled(engine, acc0, params, columns, threads, function)
    parts = [engine.split(out) for _, out in runs]
    return tuple(np.stack([part[i] for part in parts]) for i in range(4))


@dataclass
class ReelRun:
    """One closed-loop run: samples every ``dt`` (``t``), model outputs ``y`` by name, the
    commanded moment ``command``, the controller's ``log``, the :func:`reel_metrics` and
    the plant states ``x`` (nx x samples)."""

    mode: str
    amplitude_deg: float
    period: float
    t: np.ndarray
    y: dict
    command: np.ndarray
    log: dict
    metrics: dict
    x: np.ndarray = None


class ReelLoop:
    """Compiled closed loops of one :class:`~offshore_ocp.models.reel.ReelLay`."""

    def __init__(self, lay, t_end=50.0, dt=0.02, substeps=None, gains=None, threads=2,
                 min_speed_ratio=0.15):
        self.lay, self.dt, self.threads = lay, float(dt), int(threads)
        self.min_speed_ratio = float(min_speed_ratio)
        self.n = int(round(t_end / self.dt))
        self.t_end = self.n * self.dt
        self.substeps = int(substeps or stable_substeps(lay, self.dt))
        self.gains = gains
        self.model = lay.casadi_model(limiter=True)
        self._functions = {}
        self.build_time = 0.0

    def controller(self, mode, knowledge=None):
        return ReelDriveController(self.lay, mode, knowledge, self.gains, self.dt,
                                   min_speed_ratio=self.min_speed_ratio)

    def function(self, mode, knowledge=None):
        """(engine, its run Function over the loop's periods, law) of ``mode``, built once."""
        knowledge = knowledge or ControllerKnowledge()
        key = (mode, knowledge)
        if key not in self._functions:
            start = time.perf_counter()
            delay = knowledge.delay_s / self.dt
            if abs(delay - round(delay)) > 1e-9:
                raise ValueError(f"delay {knowledge.delay_s} s is not a whole number of "
                                 f"controller periods of {self.dt} s")
            law = self.controller(mode, knowledge)
            engine = loop_engine(self.model, law, self.dt, self.substeps, MEASURED, 0,
                                 delay_periods=int(round(delay)))
            self._functions[key] = (engine, engine.run_function(self.n), law)
            self.build_time += time.perf_counter() - start
        return self._functions[key]

    def outputs(self, mode, params, knowledge=None, stepped=False):
        """(Y, U, LOG, X) of ``mode`` for each plant parameter column of ``params``
        (:func:`run_parameters`)."""
        engine, F, law = self.function(mode, knowledge)
        return run_parameters(engine, law, self.model.x0, params, self.n, self.threads, F, stepped)

    def run(self, mode, cases, knowledge=None, params=None, stepped=False):
        """Runs of ``mode`` for each (amplitude_deg, period) in ``cases``; ``params``
        (optional) overrides the whole plant parameter columns."""
        cases = [tuple(map(float, c)) for c in cases]
        if params is None:
            params = np.column_stack([self.lay.parameters(A, T) for A, T in cases])
        Y, U, L, X = self.outputs(mode, params, knowledge, stepped)
        law = self.function(mode, knowledge)[2]
        t = np.arange(self.n) * self.dt
        runs = []
        for i, (A, T) in enumerate(cases):
            y = {name: Y[i, j] for j, name in enumerate(self.model.output_names)}
            log = {name: L[i, j] for j, name in enumerate(law.log_names)}
            runs.append(ReelRun(mode, A, T, t, y, U[i, 0], log,
                                reel_metrics(y, self.lay.omega0, self.dt), X[i]))
        return runs
