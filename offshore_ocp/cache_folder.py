"""Where the package's disk caches live (compiled CasADi Functions, hulls' RAO tables).

The root: ``$OFFSHORE_OCP_CACHE`` if set, else ``$XDG_CACHE_HOME/offshore_ocp``, else
``~/.cache/offshore_ocp``. Each cache keeps its entries in a folder of the root named after
it (``hulls``); the compiled Functions keep theirs in ``<root>/compiled``, or in
``$OFFSHORE_OCP_CACHE`` itself when that is set (:mod:`offshore_ocp.ocp.compile_cache`).
Nothing here creates a folder.
"""
import os
from pathlib import Path

ENV = "OFFSHORE_OCP_CACHE"


def named_root():
    """The folder ``$OFFSHORE_OCP_CACHE`` names, or None when it is unset or empty."""
    value = os.environ.get(ENV)
    return Path(value).expanduser() if value else None


def cache_root():
    """The root of the caches (module docstring)."""
    named = named_root()
    if named is not None:
        return named
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base).expanduser() / "offshore_ocp"
