"""The device registry: one line per device package.

``io/config.py`` picks a problem file's schema here and ``cli.py`` the verbs a device
offers; neither names a device. A new device is a package with a ``DEVICE`` and a line here.
"""
from .aframe import DEVICE as _AFRAME
from .base import Device
from .jib_crane import DEVICE as _JIB_CRANE
from .reel_lay import DEVICE as _REEL_LAY

REGISTRY: dict[str, Device] = {d.name: d for d in (_AFRAME, _JIB_CRANE, _REEL_LAY)}


def device_of(cfg) -> Device:
    return REGISTRY[cfg.device]


def offering(verb: str) -> list[str]:
    """The names of the devices that offer ``verb``."""
    return [name for name, d in REGISTRY.items() if d.offers(verb)]


def build_problem(cfg, source=None, method=None):
    """The Ocp a problem file describes (for ``method``; default the file's own). The memory
    estimate of a multiple-shooting NLP applies to the methods that build one (ipopt, sqp):
    Nelder-Mead simulates, and a device's own runs (the reel's pid) build no NLP."""
    from ..ocp.multiple_shooting import SOLVER_OPTIONS
    from ..ocp.size import check_ocp_size
    method = method or cfg.solver.method
    ocp = device_of(cfg).problem.build(cfg, method)
    if method in SOLVER_OPTIONS:
        check_ocp_size(ocp)
    ocp.source = source
    return ocp
