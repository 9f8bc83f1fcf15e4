"""The vessel motion a problem file describes: pseudo-harmonic series or an irregular sea.

An irregular sea (``vessel.sea_state``) is one JONSWAP sea, or with ``swell`` a wind sea plus
a swell, or with ``change`` a crossfade from the file's sea to another (:mod:`.sea_mix`,
which also gives the seeds of the swell and of the sea changed to). Every sea drawn here
shares the RAO table, ``n_components``, ``discretisation`` and ``min_amplitude`` (applied
to each sea's components before they are mixed).
"""
from . import HarmonicSeries, VesselMotion

DOFS = ("surge", "sway", "heave", "roll", "pitch", "yaw")


def vessel_motion(cfg):
    """VesselMotion from ``vessel.motion`` (10.40)/(10.43), or from ``vessel.sea_state``."""
    if cfg.vessel.sea_state is not None:
        return sea_state_motion(cfg.vessel.sea_state, vessel_rao(cfg.vessel))
    series = {}
    for dof in DOFS:
        terms = getattr(cfg.vessel.motion, dof)
        series[dof] = HarmonicSeries(0.0, tuple(h.amplitude_si() for h in terms),
                                     tuple(h.omega for h in terms), tuple(h.phase_si() for h in terms))
    return VesselMotion(**series)


def vessel_rao(vessel):
    """The RAO table of a ``VesselConfig``: its sea state's rao_file, its hull, or the shipped one."""
    from .rao_files import sea_rao_table
    sea = vessel.sea_state
    try:
        return sea_rao_table(sea, vessel.hull)
    except ValueError as err:
        key = "vessel.sea_state." if sea is not None and sea.rao_file is not None else "vessel."
        raise ValueError(f"{key}{err}") from None


def sea_state_motion(sea, rao=None):
    """The VesselMotion of a ``SeaStateConfig``: its sea, plus its swell, or crossfaded to its change,
    through ``rao`` (a RaoTable; None: ``sea.rao_file``'s table, else the shipped vessel's)."""
    from .rao_files import sea_rao_table
    from .sea_mix import CHANGE_STREAM, SWELL_STREAM, crossfade, derived_seed, superpose
    rao = sea_rao_table(sea) if rao is None else rao
    motion = _draw(sea, rao, sea.hs, sea.tp, sea.seed)
    if sea.swell is not None:
        s = sea.swell
        heading = sea.heading_deg if s.heading_deg is None else s.heading_deg
        swell = _draw(sea, rao, s.hs, s.tp, derived_seed(sea.seed, SWELL_STREAM), heading_deg=heading,
                      gamma=s.gamma, spreading_s=s.spreading_s, omega_range=None)
        motion = superpose(motion, swell)
    if sea.change is not None:
        c = sea.change
        other = _draw(sea, rao, c.hs, sea.tp if c.tp is None else c.tp, derived_seed(sea.seed, CHANGE_STREAM))
        motion = crossfade(motion, other, c.duration_s)
    return motion


def _draw(sea, rao, hs, tp, seed, **override):
    """One JONSWAP sea's motion with the keys of ``sea`` but (hs, tp, seed) and ``override``."""
    from .irregular import irregular_vessel_motion
    keys = {"heading_deg": sea.heading_deg, "gamma": sea.gamma, "spreading_s": sea.spreading_s,
            "omega_range": sea.omega_range_rad_s, **override}
    return irregular_vessel_motion(hs, tp, keys.pop("heading_deg"), seed, n_components=sea.n_components, rao=rao,
                                   discretisation=sea.discretisation, min_amplitude=sea.min_amplitude, **keys)
