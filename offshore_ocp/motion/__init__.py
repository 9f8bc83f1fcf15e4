"""Base (vessel) motion as functions of time, usable numerically and symbolically."""
from .transforms import deck_rotation, deck_transform
from .harmonic import HarmonicSeries, VesselMotion

__all__ = ["deck_rotation", "deck_transform", "HarmonicSeries", "VesselMotion"]
