"""A-frame heave compensation (section 10.2): the simplified model optimised, the full
RFEM model verified, MPC and PID in closed loop in an irregular sea."""
from ..base import Device
from .schema import AFrameProblem

DEVICE = Device(name="aframe", schema=AFrameProblem, package=__name__,
                methods=("ipopt", "sqp", "nelder-mead"),
                verbs=frozenset({"verify", "simulate", "operability", "codegen", "vessel", "fmu"}))
