"""Feedback control that knows no device: the closed-loop engine and its laws, a discrete
PID, receding-horizon MPC, predictors, the MRU filter."""
from .controller import Controller
from .period_step import period_step_function
from .pid import PID

__all__ = ["PID", "Controller", "period_step_function"]
