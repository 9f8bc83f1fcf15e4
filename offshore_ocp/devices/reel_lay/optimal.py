"""The optimal drive moment of a reel-lay file: direct multiple shooting + IPOPT.

With the vessel's motion known over the whole horizon, find the drive moment (piecewise
constant on the shooting grid) that keeps the pipe tension nearest its nominal value,

    min  int_0^T ((U_F - U_F0) / 100 kN)^2 dt
    s.t. |M_drive omega| <= P_max,  |M_brake(omega) + M_drive| / r_R <= F_max  (every RK4 step)

on the reel + lumped pipeline model the closed loops run (its converter limiter off:
the limits are constraints here), started from the active closed loop's run (its
applied moment averaged per interval, its states at the nodes).

The optimisation model and the plant differ in one place, the seabed contact. The
plant's contact switches on over 1 mm of penetration, and the touchdown node lifts off
and lands every wave (up to 36 cm where the power limit binds). To a Newton method that
is a kink in the dynamics: IPOPT never converged there (300 iterations on 20 s, with
either Hessian, from warm or cold starts, with moment-rate regularisation). With the
contact smoothed over ``solver.contact_smoothing_m`` (2 cm) it converges in 36-48
iterations (0.01 m: 68 iterations). The optimal moment is then replayed open loop on the
plant, with the converter's limiter on, and the summary's figures are the replay's;
the model's own are under ``optimisation_model``. This is the document's scheme of
section 10.2 (optimise on a simplified model, verify on the full one).

``solver.continuation`` solves in stages: first with the power limit loosened, then from
that solution with the file's limit (on the exact Hessian by default). It was needed
before the contact was smoothed and is kept for harder limits.
"""
import copy
import dataclasses
from dataclasses import dataclass

import numpy as np

from ...ocp import Ocp
from .loop import stable_substeps
from .metrics import reel_metrics

MOMENT_UNIT = 1e6      # the optimiser's control is the drive moment in MN m
# The closed loop is a good start; IPOPT's default barrier (mu = 0.1) throws it away
# (measured: 15 iterations on 50 s without getting back to the PI's tension deviation),
# a small initial barrier keeps it (20 s: 12 iterations, deviation 14 -> 0.18 kN RMS).
WARM_START = {"ipopt.mu_init": 1e-4, "ipopt.warm_start_init_point": "yes",
              "ipopt.warm_start_bound_push": 1e-6, "ipopt.warm_start_mult_bound_push": 1e-6}


def drive_ocp(lay, amplitude_deg, period, horizon, intervals, steps, limiter=False):
    """The Ocp above for the sea (A, T) (not solved); ``limiter``: the converter's limits
    applied to the moment (for a replay) besides being constraints."""
    ocp = Ocp(lay.casadi_model(limiter=limiter, moment_unit=MOMENT_UNIT), horizon, intervals, steps)
    ocp.param_values = lay.parameters(amplitude_deg, period)
    y = ocp.y
    ocp.minimize_least_squares((y["top_tension"] - lay.T0) / 1e5, name="tension_deviation")
    # (the limits divided by themselves: 69 iterations instead of 56 on the reference sea,
    # and no help where they bind; IPOPT's own gradient scaling is left to do it)
    ocp.bound(y["drive_power"], -lay.limits.power, lay.limits.power, name="drive_power")
    ocp.bound(y["structure_force"], -lay.limits.force, lay.limits.force, name="structure_force")
    return ocp


def guess_from_run(ocp, run):
    """(drive guess per interval, states at the nodes) from a closed-loop run sampled on
    a grid that the shooting grid divides."""
    N = ocp.intervals
    k = run.t.size // N
    if k < 1 or k * N != run.t.size:
        raise ValueError(f"interval_s: the {N} shooting intervals must divide the closed loop's "
                         f"{run.t.size} controller periods")
    theta = run.y["drive_moment"].reshape(N, k).mean(axis=1) / MOMENT_UNIT
    X = np.hstack([run.x[:, ::k], run.x[:, -1:]])
    return theta, X


@dataclass
class OptimalDrive:
    """``result``: the solution on the optimisation model; ``replay``: its moment run on
    the plant (what the summary's figures and :meth:`on_grid` show)."""
    result: object
    replay: object
    summary: dict
    success: bool

    def on_grid(self, t):
        r = self.replay
        return {"tension_N": np.interp(t, r.t, r.y["top_tension"]),
                "reel_speed_rad_s": np.interp(t, r.t, r.y["reel_speed"]),
                "drive_moment_Nm": np.interp(t, r.t, r.y["drive_moment"])}


def with_power_limit(lay, factor):
    """A shallow copy of the lay with its drive power limit times ``factor``."""
    looser = copy.copy(lay)
    looser.limits = dataclasses.replace(lay.limits, power=lay.limits.power * factor)
    return looser


def replay_on_plant(plant, ocp, theta, amplitude_deg, period):
    """The piecewise-constant moment ``theta`` (MN m per interval) run open loop on the
    plant lay in the sea (A, T) from its own steady state, through the converter's
    limiter, with RK4 steps as fine as the closed loops' (``stable_substeps``).
    Returns (run, metrics, RK4 steps per interval)."""
    steps = max(ocp.steps, stable_substeps(plant, ocp.interval_length))
    plant_ocp = drive_ocp(plant, amplitude_deg, period, ocp.horizon, ocp.intervals, steps, limiter=True)
    run = plant_ocp.simulate(theta)
    return run, reel_metrics(run.y, plant.omega0, ocp.interval_length / steps), steps


def solve_optimal(ocp, active_run, cfg):
    """Solve the optimal drive from the active closed loop's run; with
    ``solver.continuation``, through the looser power limits first (their stages are in
    the summary's ``continuation``; the times and iterations at the top are the totals).
    The figures are the replay's on the plant (``ocp.setup.lay``), the optimisation
    model's own under ``optimisation_model``."""
    lay, plant = ocp.setup.model_lay, ocp.setup.lay
    theta, X = guess_from_run(ocp, active_run)
    if lay is not plant:
        # the plant's states do not fit the smoothed model's start (its static state
        # differs, on coarse chains by decimetres at the touchdown node): the model's own
        # run of the PI's moment starts the states instead
        X = None
    ip, cont, sw = cfg.solver.ipopt, cfg.solver.continuation, cfg.vessel_swaying
    dt = ocp.interval_length / ocp.steps
    options = {"ipopt.tol": ip.tol, "ipopt.max_iter": ip.max_iter,
               "ipopt.linear_solver": ip.linear_solver, **WARM_START}
    solve = dict(threads=cfg.solver.threads, jit=cfg.solver.jit, options=options,
                 path_curvature=ip.path_curvature)
    stages = []
    for factor in (cont.power_factors if cont is not None else ()):
        stage = drive_ocp(with_power_limit(lay, factor), sw.amplitude_deg, sw.period_s, ocp.horizon,
                          ocp.intervals, ocp.steps)
        r = stage.solve("ipopt", initial_guess=theta, state_guess=X, hessian=ip.hessian, **solve)
        stages.append({"power_factor": factor, "power_limit_kW": lay.limits.power * factor / 1e3,
                       "hessian": ip.hessian, **{k: r.stats[k] for k in
                                                 ("status", "success", "iterations", "build_time_s", "solve_time_s")},
                       "delta_U_F_kN": reel_metrics(r.y, lay.omega0, dt)["delta_U_F_kN"]})
        theta = r.theta
        X = np.vstack([r.x[n][::ocp.steps] for n in ocp.x.names])
    hessian = cont.final_hessian if cont is not None else ip.hessian
    result = ocp.solve("ipopt", initial_guess=theta, state_guess=X, hessian=hessian, **solve)
    st = result.stats
    replay, summary, replay_steps = replay_on_plant(plant, ocp, result.theta, sw.amplitude_deg, sw.period_s)
    summary["optimisation_model"] = {
        "contact_smoothing_m": lay.pipe.cfg.seabed.smoothing,
        **reel_metrics(result.y, lay.omega0, dt),
        "max_bound_violation": st["max_violation"]}
    summary["plant"] = {"contact_smoothing_m": plant.pipe.cfg.seabed.smoothing, "limiter": True,
                        "rk4_steps_per_interval": replay_steps,
                        "max_bound_violation": replay.stats["max_violation"]}
    summary.update({"objective": float(result.objective), "status": st["status"],
                    "success": bool(st["success"]),
                    "iterations": st["iterations"] + sum(g["iterations"] for g in stages),
                    "build_time_s": st["build_time_s"] + sum(g["build_time_s"] for g in stages),
                    "solve_time_s": st["solve_time_s"] + sum(g["solve_time_s"] for g in stages),
                    "max_bound_violation": st["max_violation"], "intervals": ocp.intervals,
                    "steps_per_interval": ocp.steps, "hessian": hessian,
                    "continuation": stages,
                    "nlp_variables": st["nlp_variables"],
                    "solver_options": st["options"]})
    return OptimalDrive(result, replay, summary, bool(st["success"]))
