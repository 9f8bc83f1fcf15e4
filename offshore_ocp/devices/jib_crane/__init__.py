"""Jib crane with the auxiliary stabilising system (section 10.3): IK, Fourier starts,
Nelder-Mead and multiple shooting, the flexible full model, closed loops in a sea."""
from ..base import Device
from .schema import JibCraneProblem

DEVICE = Device(name="jib_crane", schema=JibCraneProblem, package=__name__,
                methods=("ipopt", "sqp", "nelder-mead", "ik"),
                verbs=frozenset({"verify", "simulate", "operability", "codegen", "vessel", "fmu"}))
