"""Base (vessel) motion as functions of time, usable numerically and symbolically."""
from .transforms import deck_rotation, deck_transform
from .harmonic import HarmonicSeries, VesselMotion

__all__ = ["deck_rotation", "deck_transform", "HarmonicSeries", "VesselMotion"]

# Irregular seas: JONSWAP spectrum (DNV-RP-C205), RAO tables, wave synthesis.
from .spectrum import jonswap, jonswap_gamma, pierson_moskowitz, cos2s_spreading
from .rao import RaoTable, load_rao, default_rao_file
from .irregular import (IrregularSea, WaveComponents, irregular_sea, irregular_vessel_motion,
                        point_kinematics, response_std, wave_components)

__all__ += ["jonswap", "jonswap_gamma", "pierson_moskowitz", "cos2s_spreading",
            "RaoTable", "load_rao", "default_rao_file",
            "IrregularSea", "WaveComponents", "irregular_sea", "irregular_vessel_motion",
            "point_kinematics", "response_std", "wave_components"]
