"""Problem definition and transcriptions (multiple shooting, single shooting)."""
from .controls import HarmonicDrive, PiecewiseConstant, SplineDrive
from .problem import Ocp
from .result import Result
from .solve import METHODS

__all__ = ["Ocp", "Result", "PiecewiseConstant", "SplineDrive", "HarmonicDrive", "METHODS"]
