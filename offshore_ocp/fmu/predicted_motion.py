"""The real-time iteration's law (``control/rti_law.py``) with its motion prediction read as
measured channels, so that the controller FMU holds the MPC and takes the prediction as
inputs (the predictors are not CasADi Functions: they run outside, in the simulator).

At sample j the channels ``predicted_<c>_<s>`` and ``predicted_<rate c>_<s>``, s = 0 .. d + N,
are the predictor's values and rates of channel c at samples j .. j + d + N, made from what
the MRU had measured by sample j (what ``predictor.predict(j, d + N)`` returns). They are
buffered with the measurement, so the law of period k sees the prediction made at sample
max(k - d, 0), as the loop engine's MPC does; from it this law builds the RTI's inputs
(the carry steps' flags and motion, the horizon's motion) as :func:`~offshore_ocp.control.rti_law.prediction_columns`
does, with min(k, d) carry steps.
"""
import casadi as ca
import numpy as np

from ..control.rti_law import predictions


def prediction_names(channels, rate_channels, samples):
    """The inputs' names: every channel's values at the samples, then every rate's."""
    return (tuple(f"predicted_{c}_{s}" for c in channels for s in range(samples))
            + tuple(f"predicted_{c}_{s}" for c in rate_channels for s in range(samples)))


def hermite_inputs(values, rates):
    """The per-interval inputs of a cubic Hermite motion (``motion/hermite.py``'s
    ``interval_inputs``: q_0, q'_0, q_1, q'_1 per column) in CasADi operations, from
    (samples x channels) values and rates."""
    return ca.vertcat(values[:-1, :].T, rates[:-1, :].T, values[1:, :].T, rates[1:, :].T)


def predicted_inputs(predictor, law, periods):
    """{input name: array over samples 0 .. periods - 1} of a :class:`PredictedMotionLaw`:
    at sample j what ``predictor`` gives from the MRU's record up to j, j .. j + d + N.
    The predictor is asked at the samples the loop engine's columns ask it at
    (:func:`~offshore_ocp.control.rti_law.prediction_columns`: max(k - d, 0) at period k),
    so that the blocks it predicts at once, and with them the last bits of every prediction,
    are the engine's: the MPC's plan can amplify a difference in the last bit."""
    d = law.d
    seen = np.maximum(np.arange(int(periods) + d) - d, 0)
    values, rates = predictions(predictor, seen, law.samples - 1)
    rows = [np.r_[v.T.ravel(), r.T.ravel()] for v, r in zip(values[d:], rates[d:])]
    return dict(zip(law.names, np.column_stack(rows)))


class PredictedMotionLaw:
    """``step(t, m, memory) -> (command, next memory, log)`` of ``law`` (an RtiLaw) whose
    inputs are made from the predicted channels in ``m``; ``hermite(values, rates)`` turns
    (samples x channels) values and rates into the model's per-interval motion inputs (the
    cubic Hermite data of ``motion/hermite.py`` unless told)."""

    symbol = ca.MX

    def __init__(self, law, period, channels, rate_channels, hermite=hermite_inputs):
        self.law, self.period = law, float(period)
        self.d, self.N = law.delay, law.layout.N
        self.samples = self.d + self.N + 1
        self.channels, self.rate_channels, self.hermite = tuple(channels), tuple(rate_channels), hermite
        self.names = prediction_names(channels, rate_channels, self.samples)
        self.n_state, self.log_names = law.n_state, law.log_names

    def initial_state(self):
        return self.law.initial_state()

    def _columns(self, m, lag):
        d, N = self.d, self.N
        values = ca.horzcat(*[ca.vertcat(*[m[f"predicted_{c}_{s}"] for s in range(self.samples)])
                              for c in self.channels])
        rates = ca.horzcat(*[ca.vertcat(*[m[f"predicted_{c}_{s}"] for s in range(self.samples)])
                             for c in self.rate_channels])
        motion = self.hermite(values, rates)                        # nd x (d + N)
        nd = motion.shape[0]
        carry = ca.horzcat(ca.MX.zeros(nd, d - lag), motion[:, :lag]) if d else ca.MX(nd, 0)
        mask = ca.vertcat(ca.DM.zeros(d - lag), ca.DM.ones(lag)) if d else ca.MX(0, 1)
        return ca.vertcat(mask, ca.vec(carry), ca.vec(motion[:, lag:lag + N]))

    def step(self, t, m, memory):
        k = t / self.period
        inputs = self._columns(m, self.d)
        for lag in range(self.d - 1, -1, -1):                       # min(k, d) carry steps
            inputs = ca.if_else(k < lag + 0.5, self._columns(m, lag), inputs)
        return self.law.step(t, m, memory, inputs)
