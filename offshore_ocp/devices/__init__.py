"""Scenario builders: a validated problem file -> an :class:`~offshore_ocp.Ocp` and its report.

Each device module gives ``build(cfg, method) -> Ocp``, ``summary(ocp, result, idle)``,
``trajectory_table(ocp, result, idle)``, ``plot(ocp, result, idle, path)`` and
``format_summary(summary)``; optionally ``solve(cfg, ocp, method, options)`` when a
method needs more than ``ocp.solve`` (the jib crane's IK warm start, say). A device whose
main job is a set of runs rather than one OCP (the reel lay's passive and active closed
loops) gives ``report(cfg, ocp, method) -> (summary, table, plot, success)`` and its
``METHODS`` instead, and may give ``sweep(cfg)`` for ``ocp sweep``.
"""
from . import aframe, jib_crane, reel_lay

DEVICES = {"aframe": aframe, "jib_crane": jib_crane, "reel_lay": reel_lay}


def device_of(cfg):
    return DEVICES[cfg.device]


def build_problem(cfg, source=None, method=None):
    """The Ocp a problem file describes (for ``method``; default the file's own)."""
    ocp = device_of(cfg).build(cfg, method or cfg.solver.method)
    ocp.info["source"] = source
    return ocp
