"""offshore_ocp: optimal control of offshore cranes and pipe-lay equipment, on CasADi."""
import os

from .version import __version__

# The matrices here are small (an AR fit, a 3x3 solve): a threaded BLAS only costs, and on a
# busy machine its spinning threads made an AR fit 40x slower. Set before numpy loads; a
# value the user set is kept. Dask's workers set the same themselves.
for _name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_name, "1")

#: the API's names and their modules, imported on first use (PEP 562): the ``ocp`` command
#: installs its signal handlers before CasADi loads, so a Ctrl-C then is handled too
_LAZY = {"Model": "models", "Ocp": "ocp", "Result": "ocp", "SplineDrive": "ocp", "HarmonicDrive": "ocp",
         "PiecewiseConstant": "ocp"}

__all__ = ["Model", "Ocp", "Result", "SplineDrive", "HarmonicDrive", "PiecewiseConstant",
           "load_problem", "__version__"]


def load_problem(path):
    """The problem a YAML file describes, as an :class:`Ocp` ready to solve or extend."""
    from .devices import build_problem
    from .io.config import load_config
    return build_problem(load_config(path), source=str(path))


def __getattr__(name):
    if name in _LAZY:
        import importlib
        return getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
