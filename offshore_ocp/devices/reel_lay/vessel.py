"""What ``ocp vessel`` shows of a reel-lay file: the RAOs of ``vessel_swaying.sea`` and the ramp
tip. The file has no sea of its own (each operability case has its Hs and Tp): ``ocp vessel
--hs --tp`` gives one."""
from ...analysis.vessel_response import VesselView
from ...motion.rao import load_rao
from ...motion.rao_files import sea_rao_table


def swaying_rao(cfg):
    """The RAO table of ``vessel_swaying.sea`` (its rao_file, its hull); None: the shipped vessel."""
    sea = cfg.vessel_swaying.sea
    if sea.rao_file is None and sea.hull is None:
        return None
    try:
        return sea_rao_table(sea, sea.hull)
    except ValueError as err:
        raise ValueError(f"vessel_swaying.sea.{err}") from None


def view(cfg, sea=None):
    tip = cfg.ramp_tip
    return VesselView(swaying_rao(cfg) or load_rao(), sea, {"ramp_tip": (tip.aft, 0.0, tip.above)})
