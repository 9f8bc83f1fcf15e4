"""Active pipe-lay reel drive (section 10.4): lumped-mass pipeline, reel and converter,
passive / active / optimal drives, the Fig. 10.38 sweep, operability in irregular seas."""
from ..base import Device
from .schema import ReelLayProblem

DEVICE = Device(name="reel_lay", schema=ReelLayProblem, package=__name__,
                methods=("pid", "ipopt"), solve_kind="runs", verbs=frozenset({"sweep", "operability", "vessel"}))
