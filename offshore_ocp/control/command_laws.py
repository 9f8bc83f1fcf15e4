"""The two laws of the loop engine (``control/loop_engine.py``) that decide nothing.

- :class:`Idle`: the drives at rest (zero commands), the reference the controllers are
  measured by.
- :class:`GivenCommand`: the command of each period read from the loop's columns, the
  law's inputs: a drive computed beforehand and replayed without feedback, or the answer of
  a controller that runs in Python between the periods (``control/stepped_loop.py``).
"""
import casadi as ca


class Idle:
    n_state = 0
    log_names = ()

    def __init__(self, n_controls=1):
        self.n_controls = int(n_controls)

    def initial_state(self):
        return []

    def step(self, t, m, state):
        return ca.SX.zeros(self.n_controls), ca.SX(0, 1), ca.SX(0, 1)


class GivenCommand:
    """u_k = the law's inputs of period k (``n_controls`` rows)."""

    n_state = 0
    log_names = ()

    def __init__(self, n_controls=1):
        self.n_controls = self.n_inputs = int(n_controls)

    def initial_state(self):
        return []

    def step(self, t, m, state, inputs):
        return inputs, ca.SX(0, 1), ca.SX(0, 1)
