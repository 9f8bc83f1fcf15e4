"""The vessel motion a problem file describes: pseudo-harmonic series or an irregular sea."""
from . import HarmonicSeries, VesselMotion

DOFS = ("surge", "sway", "heave", "roll", "pitch", "yaw")


def vessel_motion(cfg):
    """VesselMotion from ``vessel.motion`` (10.40)/(10.43), or from ``vessel.sea_state``."""
    sea = cfg.vessel.sea_state
    if sea is not None:
        from .irregular import irregular_vessel_motion
        from .rao import load_rao
        rao = load_rao(sea.rao_file, axes=sea.rao_axes) if sea.rao_file else None
        return irregular_vessel_motion(
            sea.hs, sea.tp, sea.heading_deg, sea.seed, n_components=sea.n_components,
            gamma=sea.gamma, spreading_s=sea.spreading_s, rao=rao,
            omega_range=sea.omega_range_rad_s, discretisation=sea.discretisation,
            min_amplitude=sea.min_amplitude)
    series = {}
    for dof in DOFS:
        terms = getattr(cfg.vessel.motion, dof)
        series[dof] = HarmonicSeries(0.0, tuple(h.amplitude_si() for h in terms),
                                     tuple(h.omega for h in terms), tuple(h.phase_si() for h in terms))
    return VesselMotion(**series)
