"""What ``ocp vessel`` shows of a jib-crane file: the vessel's RAOs, its sea and the crane tip."""
import numpy as np

from ...analysis.vessel_response import VesselView
from ...motion.vessel import vessel_rao
from .problem import parameters


def crane_tip(cfg):
    """The jib tip G in deck axes at rest: the pedestal plus T_G's tip (10.52)."""
    params = parameters(cfg)
    _, tip = params.jib_transform()
    return tuple(float(c) for c in np.asarray(params.pedestal) + tip)


def view(cfg, sea=None):
    return VesselView(vessel_rao(cfg.vessel), sea or cfg.vessel.sea_state, {"crane_tip": crane_tip(cfg)})
