"""The drives at rest as a law of the loop engine (``control/loop_engine.py``): zero
commands, no memory; the reference run every controller is measured by."""
import casadi as ca


class IdleLaw:
    name = "idle"
    n_state = 0
    log_names = ()

    def __init__(self, n_controls=1):
        self.n_controls = int(n_controls)

    def initial_state(self):
        return []

    def step(self, t, m, state):
        return ca.SX.zeros(self.n_controls), ca.SX(0, 1), ca.SX(0, 1)
