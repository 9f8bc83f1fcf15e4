"""Scenario builders: a validated problem file -> an :class:`~offshore_ocp.Ocp` and its report.

Each device module gives ``build(cfg, method) -> Ocp``, ``summary(ocp, result, idle)``,
``trajectory_table(ocp, result, idle)`` and ``plot(ocp, result, idle, path)``.
"""
from . import aframe

DEVICES = {"aframe": aframe}


def device_of(cfg):
    return DEVICES[cfg.device]


def build_problem(cfg, source=None, method=None):
    """The Ocp a problem file describes (for ``method``; default the file's own)."""
    ocp = device_of(cfg).build(cfg, method or cfg.solver.method)
    ocp.info["source"] = source
    return ocp
