"""Base (vessel) motion as functions of time, usable numerically and symbolically."""
from .harmonic import HarmonicSeries, VesselMotion
from .transforms import deck_rotation, deck_transform

__all__ = ["deck_rotation", "deck_transform", "HarmonicSeries", "VesselMotion"]

# Irregular seas: JONSWAP spectrum (DNV-RP-C205), RAO tables, wave synthesis.
from .irregular import (
                        IrregularSea,
                        WaveComponents,
                        irregular_sea,
                        irregular_vessel_motion,
                        point_kinematics,
                        response_std,
                        wave_components,
)
from .rao import RaoTable, default_rao_file, load_rao
from .spectrum import cos2s_spreading, jonswap, jonswap_gamma, pierson_moskowitz

__all__ += ["jonswap", "jonswap_gamma", "pierson_moskowitz", "cos2s_spreading",
            "RaoTable", "load_rao", "default_rao_file",
            "IrregularSea", "WaveComponents", "irregular_sea", "irregular_vessel_motion",
            "point_kinematics", "response_std", "wave_components"]
