"""Feedback control that knows no device: a discrete PID, sampled-data closed loops of a
model against a plant, receding-horizon MPC, predictors, the MRU filter."""
from .closed_loop import ClosedLoopResult, ClosedLoopSimulator, period_step_function, simulate_closed_loop
from .controller import Controller
from .pid import PID

__all__ = ["PID", "Controller", "ClosedLoopSimulator", "ClosedLoopResult", "period_step_function",
           "simulate_closed_loop"]
