"""Closed-loop runs of the reel-lay model: passive brake, active drive, speed PID.

Each controller mode is compiled once with the plant into a loop Function
(:mod:`~offshore_ocp.control.sampled_loop`) and evaluated for many sea cases at once
(``map`` over threads): the Fig. 10.38 sweep is two calls. Plant errors are not needed
here (the plant is the true model); the controller's wrong knowledge lives in
:class:`~offshore_ocp.control.reel_drive.ControllerKnowledge`.
"""
import math
import time
from dataclasses import dataclass

import numpy as np

from ...control.sampled_loop import loop_function, run_cases
from .drive import MEASURED, ControllerKnowledge, ReelDriveController
from .metrics import reel_metrics


def stable_substeps(lay, period, safety=1.0):
    """RK4 steps per controller period so that ``h w_max <= safety`` (w_max the highest
    axial frequency of one pipe segment between two node masses, 2 sqrt(k / m_node))."""
    pipe = lay.pipe
    m_node = pipe.cfg.pipe.mass_per_length * pipe.l0
    w_max = 2.0 * math.sqrt(pipe.k / m_node)
    return max(1, math.ceil(period * w_max / safety))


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
        knowledge = knowledge or ControllerKnowledge()
        key = (mode, knowledge)
        if key not in self._functions:
            start = time.perf_counter()
            delay = knowledge.delay_s / self.dt
            if abs(delay - round(delay)) > 1e-9:
                raise ValueError(f"delay {knowledge.delay_s} s is not a whole number of "
                                 f"controller periods of {self.dt} s")
            ctrl = self.controller(mode, knowledge)
            F = loop_function(self.model, ctrl, self.dt, self.substeps, MEASURED, self.n,
                              int(round(delay)))
            self._functions[key] = (F, ctrl)
            self.build_time += time.perf_counter() - start
        return self._functions[key]

    def run(self, mode, cases, knowledge=None, params=None):
        """Runs of ``mode`` for each (amplitude_deg, period) in ``cases``; ``params``
        (optional) overrides the whole plant parameter columns."""
        F, ctrl = self.function(mode, knowledge)
        cases = [tuple(map(float, c)) for c in cases]
        if params is None:
            params = np.column_stack([self.lay.parameters(A, T) for A, T in cases])
        Y, U, L, X = run_cases(F, self.model.x0, params, self.threads)
        t = np.arange(self.n) * self.dt
        runs = []
        for i, (A, T) in enumerate(cases):
            y = {name: Y[i, j] for j, name in enumerate(self.model.output_names)}
            log = {name: L[i, j] for j, name in enumerate(ctrl.log_names)}
            runs.append(ReelRun(mode, A, T, t, y, U[i, 0], log,
                                reel_metrics(y, self.lay.omega0, self.dt), X[i]))
        return runs
