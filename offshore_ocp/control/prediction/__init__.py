"""Predictors of the vessel's or the pulley's motion over a controller's horizon, each fitted
only on what the motion reference unit has measured (and perfect preview, the bound).

Every predictor answers ``predict(k, n)``: the motion's values and rates at samples
k .. k + n (arrays (n + 1) x channels), sample k the newest the controller may use
(records may start before the loop's step 0: ``offset``).

- ``multistep`` (:mod:`.multistep`): direct multi-step least squares on the values, rates
  and accelerations measured;
- ``kalman`` (:mod:`.kalman`): a Kalman filter on damped oscillators identified from the
  recent spectrum;
- ``autoregressive`` (:mod:`.autoregressive`): AR(24) on values and rates apart, fitted
  for the one-step error (the reference);
- ``perfect`` (:mod:`.perfect`): the true future.
"""
from .autoregressive import AutoregressivePredictor
from .kalman import KalmanPredictor
from .multistep import MultistepPredictor
from .perfect import PerfectPreview

PREDICTORS = ("multistep", "kalman", "autoregressive", "perfect")


def samples(seconds, period):
    return max(1, int(round(seconds / period)))


def predictor_from_config(mpc, period, exact, measured, offset, kind=None):
    """The predictor a ``closed_loop.mpc`` block asks for (``kind`` overrides its
    ``predictor``): perfect preview on the ``exact`` (values, rates) record, the others
    fitted online on the ``measured`` records (values, rates[, accelerations]). ``kind`` may
    also be a callable ``(period, exact, measured, offset) -> predictor`` (a study's own)."""
    kind = kind or mpc.predictor
    T = float(period)
    if callable(kind):
        return kind(T, exact, measured, offset)
    if kind == "perfect":
        return PerfectPreview(exact[0], exact[1], offset=offset)
    if kind == "autoregressive":
        c = mpc.autoregressive
        return AutoregressivePredictor(measured[0], measured[1], T, order=c.order, window=samples(c.window_s, T),
                                       refit_every=samples(c.refit_s, T), offset=offset)
    if kind == "multistep":
        c = mpc.multistep
        return MultistepPredictor(measured, T, order=c.order, window=samples(c.window_s, T),
                                  refit_every=samples(c.refit_s, T), offset=offset, cross_order=c.cross_order)
    if kind == "kalman":
        c = mpc.kalman
        return KalmanPredictor(measured, T, modes=c.modes, window=samples(c.window_s, T),
                               refit_every=samples(c.refit_s, T), burn_in=samples(c.burn_in_s, T), offset=offset)
    raise ValueError(f"closed_loop.mpc.predictor: {kind!r} is not one of {', '.join(PREDICTORS)}")
