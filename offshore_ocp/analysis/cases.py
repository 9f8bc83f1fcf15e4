"""The cases of an operability study and what a device must offer to run them.

A case is one realisation (seed) of one sea state (Hs, Tp, heading) with one controller.
A device that offers ``operability`` has a module ``devices/<device>/operability.py`` with

- ``CONTROLLERS``: the controller names its ``operability.controllers`` may hold;
- ``STATISTICS``: the statistics every case gives (the columns of ``cases.csv``, the names a
  criterion may use), each a float (NaN where a case cannot have it);
- ``COMPILED``: the controllers that run as one compiled loop mapped over many cases, so
  the runner hands them to a worker in batches (the others go one case per task);
- ``run_cases(cfg, cases) -> list[dict]``: the statistics of each case (all of one
  controller), in order. A case that cannot be had (a failed solve, a state gone
  non-finite) is ``{"error": "one-line reason"}``; the others must still come back.

A case is a pure function of the validated problem and its own parameters: the same case
gives the same numbers in any process, batch or order.
"""
from dataclasses import asdict, dataclass


@dataclass(frozen=True, order=True)
class Case:
    controller: str
    heading_deg: float
    tp_s: float
    hs_m: float
    seed: int

    @property
    def column(self):
        """(controller, heading, Tp): the cases a limiting-Hs search runs through."""
        return (self.controller, self.heading_deg, self.tp_s)

    @property
    def cell(self):
        """(controller, heading, Tp, Hs): the realisations of one sea state."""
        return (self.controller, self.heading_deg, self.tp_s, self.hs_m)

    def parameters(self):
        return asdict(self)


def batch_controller(cases, controllers):
    """The one controller of a batch handed to ``run_cases``, checked against the device's."""
    controller = cases[0].controller
    if any(c.controller != controller for c in cases):
        raise ValueError("run_cases takes the cases of one controller")
    if controller not in controllers:
        raise ValueError(f"controller {controller!r}: expected one of {', '.join(controllers)}")
    return controller


def cell_cases(cell, seeds):
    controller, heading, tp, hs = cell
    return [Case(controller, float(heading), float(tp), float(hs), int(s)) for s in seeds]


def with_sea_state(cfg, case, duration_s):
    """The problem ``cfg`` in the case's sea (the other sea-state keys as ``vessel.sea_state``,
    or their defaults) and with ``closed_loop.duration_s`` set: what a vessel device runs.

    A ``sea_state.swell`` stays the file's, on every case's wind sea (its heading the case's
    when ``swell.heading_deg`` is null, its phases from the case's seed); a ``sea_state.change``
    is refused (ValueError naming the key): a case is one stationary sea state."""
    from ..schema.common import SeaStateConfig, check_study_sea

    check_study_sea(cfg.vessel)
    sea = cfg.vessel.sea_state
    keys = {"hs": case.hs_m, "tp": case.tp_s, "heading_deg": case.heading_deg, "seed": case.seed}
    sea = SeaStateConfig(**keys) if sea is None else sea.model_copy(update=keys)
    vessel = cfg.vessel.model_copy(update={"sea_state": sea})
    loop = cfg.closed_loop.model_copy(update={"duration_s": float(duration_s)})
    return cfg.model_copy(update={"vessel": vessel, "closed_loop": loop})
