"""Drive-function representations: how a drive is written as a function of time."""
from .spline import CubicSpline
from .harmonic import PseudoHarmonic

__all__ = ["CubicSpline", "PseudoHarmonic"]
