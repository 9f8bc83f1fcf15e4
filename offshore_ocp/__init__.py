"""offshore_ocp: optimal control of offshore cranes and pipe-lay equipment, on CasADi."""
__version__ = "0.1.0"

from .models import Model
from .ocp import HarmonicDrive, Ocp, PiecewiseConstant, Result, SplineDrive

__all__ = ["Model", "Ocp", "Result", "SplineDrive", "HarmonicDrive", "PiecewiseConstant",
           "load_problem", "__version__"]


def load_problem(path):
    """The problem a YAML file describes, as an :class:`Ocp` ready to solve or extend."""
    from .devices import build_problem
    from .io.config import load_config
    return build_problem(load_config(path), source=str(path))
