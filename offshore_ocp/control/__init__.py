"""Feedback control: a discrete PID, a generic sampled-data closed-loop simulator and the
jib crane's load-stabilisation loops of section 10.3.5 (Fig. 10.30)."""
from .closed_loop import ClosedLoopResult, ClosedLoopSimulator, period_step_function, simulate_closed_loop
from .jib_crane_drives import DriveLimit, DriveTrajectory, Feedforward, drive_limits, servo_plant
from .jib_crane_gains import (GainRule, LoopGains, drive_sensitivities, linear_margins,
                              loop_frequencies, rule_gains)
from .jib_crane_loop import JibCraneController, JibCraneLoop, load_error_metrics, scaled_motion
from .pid import PID

__all__ = ["PID", "ClosedLoopSimulator", "ClosedLoopResult", "period_step_function",
           "simulate_closed_loop", "DriveLimit", "DriveTrajectory", "Feedforward", "GainRule",
           "JibCraneController", "JibCraneLoop", "LoopGains", "drive_limits", "drive_sensitivities",
           "linear_margins", "load_error_metrics", "loop_frequencies", "rule_gains",
           "scaled_motion", "servo_plant"]
