"""Symbolic CasADi models with one common shape (see :class:`Model`)."""
from .model import Model

__all__ = ["Model"]
