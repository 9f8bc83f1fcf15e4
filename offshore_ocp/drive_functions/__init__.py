"""Drive-function representations: how a drive is written as a function of time."""
from .harmonic import PseudoHarmonic
from .spline import CubicSpline

__all__ = ["CubicSpline", "PseudoHarmonic"]
