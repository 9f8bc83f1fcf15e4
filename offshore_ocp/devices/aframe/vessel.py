"""What ``ocp vessel`` shows of an A-frame file: the vessel's RAOs, its sea and the pulley."""
from ...analysis.vessel_response import VesselView
from ...motion.vessel import vessel_rao


def view(cfg, sea=None):
    return VesselView(vessel_rao(cfg.vessel), sea or cfg.vessel.sea_state, {"pulley": tuple(cfg.aframe.pulley)})
