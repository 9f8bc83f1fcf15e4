"""Feedback control that knows no device: a discrete PID, sampled-data closed loops of a
model against a plant, receding-horizon MPC, predictors, the MRU filter."""
from .closed_loop import ClosedLoopResult, ClosedLoopSimulator, simulate_closed_loop
from .controller import Controller
from .period_step import period_step_function
from .pid import PID

__all__ = ["PID", "Controller", "ClosedLoopSimulator", "ClosedLoopResult", "period_step_function",
           "simulate_closed_loop"]
