"""offshore_ocp: optimal control of offshore cranes and pipe-lay equipment, on CasADi."""
import os

__version__ = "0.1.0"

# The matrices here are small (an AR fit, a 3x3 solve): a threaded BLAS only costs, and on a
# busy machine its spinning threads made an AR fit 40x slower. Set before numpy loads; a
# value the user set is kept. Dask's workers set the same themselves.
for _name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_name, "1")

from .models import Model  # noqa: E402  (after the BLAS setting)
from .ocp import HarmonicDrive, Ocp, PiecewiseConstant, Result, SplineDrive  # noqa: E402

__all__ = ["Model", "Ocp", "Result", "SplineDrive", "HarmonicDrive", "PiecewiseConstant",
           "load_problem", "__version__"]


def load_problem(path):
    """The problem a YAML file describes, as an :class:`Ocp` ready to solve or extend."""
    from .devices import build_problem
    from .io.config import load_config
    return build_problem(load_config(path), source=str(path))
