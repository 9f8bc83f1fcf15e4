"""``ocp operability`` cases of the reel lay: the passive brake and the active drive in
irregular seas (the protocol of :mod:`offshore_ocp.analysis.cases`).

A case (Hs, Tp, heading, seed) is the file's reel, pipeline and controller with the
swaying ``psi(t)`` the vessel's pitch in that sea (:mod:`.irregular_swaying`): a JONSWAP
sea through the shipped vessel's RAOs (or ``vessel_swaying.sea.rao_file``'s), ramped in
over ``vessel_swaying.ramp_s``; the harmonic swaying's amplitude is 0 in every case. The
reel file has no ``vessel`` block, so the other sea-state keys are ``vessel_swaying.sea``
(``n_components``, ``gamma``, ``rao_file``, ``rao_axes``), with the defaults of
``vessel.sea_state``: the same Hs, Tp, heading and seed give the pitch every other
device's vessel sees. The active drive runs with the file's controller knowledge, as
``ocp sweep`` does.

The components are model parameters, padded to ``K = n_components``, so one compiled loop
per (controller, duration) runs every case of a batch (``map`` over threads); the loops are
kept per process (a worker is handed many batches). Each case's numbers depend only on the
problem and the case: the same case gives the same bits in a batch of any size.

Statistics (:data:`STATISTICS`, units as their names end) over the whole record from
t = 0: the (10.73) / (10.74) figures and the drive's peaks of :func:`.metrics.reel_metrics`,
the top tension's extremes (also as fractions of the static top tension at t = 0) and the
reel speed's; the swaying's standard deviation and 2 sigma after the ramp-in, where the
sea is at its full strength (a check of the sea against the RAO x JONSWAP prediction).
"""
import numpy as np

from ...analysis.cases import batch_controller
from ...analysis.loop_cache import LoopCache
from ...analysis.statistics import significant_amplitude
from .irregular_swaying import pitch_components
from .metrics import reel_metrics
from .operability_names import CONTROLLERS, STATISTICS
from .problem import knowledge_from_config, lay_from_config, loop_from_config
from .vessel import swaying_rao

__all__ = ["CONTROLLERS", "STATISTICS", "COMPILED", "run_cases", "run_seas", "case_statistics"]

COMPILED = frozenset({"passive", "active"})
BATCH = 8               # cases per mapped call: bounds the memory of the recorded states
_LOOPS = LoopCache(2)   # (problem, duration) -> ReelLoop; a few hundred MB each at 1200 s


def _loop(cfg, duration_s):
    """The file's ReelLoop over ``duration_s`` on a lay with K swaying components, kept per
    process (building the lay solves the static catenary; a loop compiles per controller)."""
    key = (cfg.model_dump_json(exclude={"operability"}), float(duration_s))
    return _LOOPS.get(key, lambda: _build(cfg, duration_s))


def _build(cfg, duration_s):
    lay = lay_from_config(cfg, swaying_components=cfg.vessel_swaying.sea.n_components)
    loop = loop_from_config(cfg, lay, t_end=duration_s)
    loop.threads = 1            # a Dask worker is one process of one thread: no map threads
    return loop


def _knowledge(cfg, controller):
    return knowledge_from_config(cfg) if controller == "active" else None


def case_statistics(y, omega0, dt, ramp_s):
    """The :data:`STATISTICS` of one run from its outputs ``y`` (dict of arrays sampled
    every ``dt`` from t = 0), the nominal reel speed and the swaying's ramp time."""
    m = reel_metrics(y, omega0, dt)
    tension = np.asarray(y["top_tension"], float)
    psi = np.asarray(y["psi"], float)
    steady = psi[np.arange(psi.size) * dt >= ramp_s - 1e-9]
    std = float(np.std(steady)) if steady.size else float("nan")
    values = dict(m, min_tension_fraction=tension.min() / tension[0],
                  max_tension_fraction=tension.max() / tension[0],
                  reel_speed_min_rad_s=m["reel_speed_min"], reel_speed_max_rad_s=m["reel_speed_max"],
                  swaying_std_deg=np.degrees(std),
                  swaying_significant_deg=np.degrees(significant_amplitude(std)))
    return {name: float(values[name]) for name in STATISTICS}


def _outcome(loop, y_rows, x):
    """A case's statistics, or its error when its outputs or states went non-finite."""
    bad = ~(np.isfinite(y_rows).all(axis=0) & np.isfinite(x).all(axis=0))
    if bad.any():
        return {"error": f"the state went non-finite at t = {np.argmax(bad) * loop.dt:.2f} s"}
    y = dict(zip(loop.model.output_names, y_rows))
    return case_statistics(y, loop.lay.omega0, loop.dt, loop.lay.reel.ramp_s)


def run_seas(cfg, controller, swayings, duration_s):
    """The outcome of each swaying (:class:`~.irregular_swaying.SwayingComponents`) with
    ``controller`` over ``duration_s``: its statistics, or ``{"error": ...}``."""
    loop = _loop(cfg, duration_s)
    knowledge = _knowledge(cfg, controller)
    outcomes = []
    for start in range(0, len(swayings), BATCH):
        chunk = swayings[start:start + BATCH]
        params = np.column_stack([loop.lay.parameters(0.0, swaying=s) for s in chunk])
        Y, _, _, X = loop.outputs(controller, params, knowledge)
        outcomes += [_outcome(loop, Y[i], X[i]) for i in range(len(chunk))]
    return outcomes


def run_cases(cfg, cases):
    """The statistics of each :class:`~offshore_ocp.analysis.cases.Case` (all of one
    controller), in order; a case whose sea cannot be drawn or whose state goes non-finite
    is ``{"error": "one-line reason"}``."""
    cases = list(cases)
    if not cases:
        return []
    if cfg.operability is None:
        raise ValueError("operability: the file has no operability block")
    controller = batch_controller(cases, CONTROLLERS)
    sea, rao = cfg.vessel_swaying.sea, swaying_rao(cfg)
    outcomes, drawn = [None] * len(cases), {}
    for i, c in enumerate(cases):
        try:
            drawn[i] = pitch_components(c.hs_m, c.tp_s, c.heading_deg, c.seed, sea.n_components,
                                        sea.gamma, rao)
        except ValueError as err:
            outcomes[i] = {"error": "sea state: " + " ".join(str(err).split())}
    if drawn:
        runs = run_seas(cfg, controller, list(drawn.values()), cfg.operability.duration_s)
        for i, outcome in zip(drawn, runs):
            outcomes[i] = outcome
    return outcomes
