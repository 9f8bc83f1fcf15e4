"""Controllers called from Python once per period, each a
:class:`~offshore_ocp.control.controller.Controller`, ``controller(k, measured) -> u_k``.

What a controller is given at step k (the ``measured`` dict, ``delay`` periods old): the
plant's state and the motion reference unit's channels at sample k - delay.

- :class:`MpcController`: receding horizon (``control/mpc.py``, ``control/rti.py``) on its
  own model, the motion over the horizon from a predictor; the delayed state is first
  carried forward over the delay with the model and the controls it has itself applied
  since. Stepped between the loop engine's periods (``control/stepped_loop.py``).
- :class:`Idle`, :class:`OpenLoopDrive`: the drives at rest, a drive computed beforehand
  replayed without feedback (the loop engine's laws of ``control/command_laws.py`` do the
  same in CasADi operations).

``clamp_acceleration``: the drives' limiter on numbers (``control/drive_limits.py``).
"""
import time

import numpy as np

from .drive_limits import clamped_acceleration as clamp_acceleration  # noqa: F401  (on numbers, for Python limiters)


class Idle:
    """The drives at rest (zero accelerations): the reference the others are measured by."""

    name = "idle"

    def __init__(self, n_controls=1):
        self.zero = np.zeros(int(n_controls))

    def __call__(self, k, measured):
        return self.zero


class OpenLoopDrive:
    name = "open-loop"

    def __init__(self, accelerations):
        a = np.asarray(accelerations, dtype=float)
        self.accelerations = a.reshape(a.shape[0], -1)     # one row per period

    def __call__(self, k, measured):
        a = self.accelerations
        return a[k] if k < a.shape[0] else np.zeros(a.shape[1])


class MpcController:
    """Receding horizon on the controller's model with a predicted vessel or pulley motion.

    ``horizon``: a :class:`~offshore_ocp.control.mpc.RecedingHorizon` whose stage inputs
    are the motion; ``predictor.predict(k, n)`` gives the motion from sample k on (two
    arrays, values and rates), ``inputs_from`` turns them into the horizon's inputs;
    ``step_model``: Function (x, u, p) -> x over one period (the delay carry-forward);
    ``limiter(x, u) -> u``: the drive's own limiter, applied to the solver's answer.
    A solve that fails is answered by the last converged plan, shifted by the steps since."""

    name = "mpc"

    def __init__(self, horizon, predictor, step_model, delay_periods, state_names, limiter,
                 inputs_from):
        self.horizon, self.predictor, self.step_model = horizon, predictor, step_model
        self.delay = int(delay_periods)
        self.state_names = tuple(state_names)
        self.limiter, self.inputs_from = limiter, inputs_from
        self.applied = []
        self.failures = 0
        self.fallbacks = 0                  # failed solves answered by the last plan
        self._plan, self._plan_age = None, 0
        self.largest_clamp = 0.0
        self.record = None                  # a ControllerRecord (control/compiled_mpc.py), when asked
        self.step_success, self.step_budget_cut = [], []
        self.prediction_times = []          # s per step, the predictor's call
        nu = horizon.model.nu
        self._zero = np.zeros(nu)

    def __call__(self, k, m):
        N, d = self.horizon.N, self.delay
        x = np.array([m[n] for n in self.state_names])
        seen = max(k - d, 0)
        start = time.perf_counter()
        values, rates = self.predictor.predict(seen, d + N)
        self.prediction_times.append(time.perf_counter() - start)
        inputs = self.inputs_from(values, rates)            # intervals seen .. seen + d + N - 1
        pf = self.horizon.fixed_values
        for j in range(k - seen):                            # carry the delayed state to now
            u = self.applied[seen + j] if seen + j < len(self.applied) else self._zero
            x = np.asarray(self.step_model(x, u, self.horizon.model_params(pf, inputs[:, j]))).ravel()
        motion = inputs[:, k - seen:k - seen + N]
        u, info = self.horizon.solve(x, motion)
        self.step_success.append(bool(info["success"]))
        self.step_budget_cut.append(bool(info.get("budget_cut", False)))
        if info["success"]:
            self._plan, self._plan_age = self.horizon.predicted()[1], 0
        else:
            # a failed solve: follow the last converged plan, one interval on, while it lasts
            self.failures += 1
            if info.get("fell_back"):           # the horizon applied its prepared plan itself
                self.fallbacks += 1
            elif self._plan is not None and self._plan_age + 1 < self._plan.shape[1]:
                self._plan_age += 1
                u = self._plan[:, self._plan_age]
                self.fallbacks += 1
        limited = np.asarray(self.limiter(x, u), dtype=float).reshape(-1)
        self.largest_clamp = max(self.largest_clamp, float(np.abs(limited - u).max()))
        self.applied.append(limited)
        if self.record is not None:
            self.record.append(x, motion, limited)
        return limited
