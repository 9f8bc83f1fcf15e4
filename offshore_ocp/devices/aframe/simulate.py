"""``ocp simulate`` for the A-frame: a heave-compensation controller in closed loop with a
plant that differs from its model, in the problem file's sea (``closed_loop`` keys).

Controllers: ``mpc`` (receding horizon, ``closed_loop.mpc``), ``pid`` (feedforward + PID,
``closed_loop.pid``, ``heave_pid.py``), ``open-loop`` and ``idle`` (the drum at rest). The
open-loop drive is optimised beforehand with the sea known: a perfect-preview receding
horizon run on the *nominal* plant without delay or noise (for compensation over minutes
this is the full-horizon optimum, which no single NLP over 6000 intervals gives in
reasonable time); its accelerations are then replayed on the real plant without feedback.

Every run goes through the loop engine (``loop.run``): idle, the PID and the replayed
drive are laws in CasADi operations compiled over the run; the MPC, whose solver is
stepped, timed and read after every sample, is called from Python between the engine's
periods (``control/stepped_loop.py``).
"""
import dataclasses

import casadi as ca
import numpy as np

from ...control.command_laws import GivenCommand, Idle
from ...control.compiled_mpc import ControllerRecord
from ...control.heave_controllers import MpcController
from ...control.mpc import horizon_from_config, interval_function
from ...control.prediction import predictor_from_config
from ...control.report import controller_line, solve_time_lines, solver_summary, step_table
from ...control.rti_law import RtiLaw, prediction_columns
from ...motion.pulley_input import NAMES, PulleyInput, interval_inputs
from ...motion.vessel import vessel_motion
from .heave_pid import FeedforwardPid
from .limiter import limiter_function
from .loop import HeaveScenario, MruRecord, run
from .model import STATE_NAMES, aframe_model
from .problem import parameters

CONTROLLERS = ("mpc", "pid", "open-loop", "idle")


def rope_limits(cfg):
    """The rope speed (m/s) and acceleration (m/s^2) limits the closed loop needs (all given)."""
    lim = cfg.limits
    for key in ("rope_speed", "rope_acceleration"):
        if getattr(lim, key) is None:
            raise ValueError(f"limits.{key}: ocp simulate needs the drive limit (null switches it off)")
    return lim.rope_speed, lim.rope_acceleration


def scenario(cfg):
    c = cfg.closed_loop
    nominal = parameters(cfg)
    plant = dataclasses.replace(nominal, rope_EA=nominal.rope_EA * c.plant.rope_stiffness_factor,
                                load_mass=nominal.load_mass * c.plant.load_mass_factor)
    speed, accel = rope_limits(cfg)
    sea = cfg.vessel.sea_state
    noise = c.mru_noise
    return HeaveScenario(
        motion=vessel_motion(cfg), plant_params=plant, duration_s=c.duration_s, period_s=c.period_s,
        substeps=c.substeps, delay_periods=int(round(c.delay_s / c.period_s)), history_s=c.history_s,
        mru_noise=(noise.position_m, noise.velocity_m_s, noise.acceleration_m_s2),
        seed=sea.seed if sea is not None else 0, settle_s=c.settle_s, speed_max=speed, accel_max=accel)


def controller_model(cfg):
    params = parameters(cfg)
    return aframe_model(params, PulleyInput(params.pulley, cfg.closed_loop.period_s)), params


def receding_horizon(cfg, solver=None, qp_solver=None, compiled=None):
    """The MPC's horizon problem on the nominal model (``solver``, ``qp_solver`` override
    the file's)."""
    c, m = cfg.closed_loop, cfg.closed_loop.mpc
    model, params = controller_model(cfg)
    y, w = model.y, m.weights
    residual = ca.vertcat((y["load_z"] - cfg.target_depth) / w.load_depth_m,
                          y["drum_angle"] * params.drum_radius / w.rope_paid_out_m,
                          y["rope_acceleration"] / w.rope_acceleration_m_s2)
    speed, accel = rope_limits(cfg)
    r = params.drum_radius
    N = int(round(m.horizon_s / c.period_s))
    return horizon_from_config(m, model, N, c.period_s, residual, NAMES,
                               {"drum_speed": (-speed / r, speed / r)},
                               {"drum_acceleration": (-accel / r, accel / r)}, solver, qp_solver, compiled)


def mru_record(cfg, sc):
    """The MRU record of the scenario, long enough for the last step's horizon."""
    return MruRecord.of(sc, margin_s=cfg.closed_loop.mpc.horizon_s + 10.0)


def mpc_controller(cfg, sc, mru, solver=None, predictor=None, qp_solver=None, compiled=None):
    horizon = receding_horizon(cfg, solver, qp_solver, compiled)
    model = horizon.model
    # on the state carried over the delay, whose drum speed is exact (drum kinematics);
    # with generated phases, the generated limiter
    limit = limiter_function(sc, parameters(cfg).drum_radius) if compiled is None else compiled["limit"]

    def limiter(x, u):
        return np.asarray(limit(x, u)).ravel()

    m = cfg.closed_loop.mpc
    pred = predictor_from_config(m, sc.period_s, (mru.position, mru.velocity), mru.measured, mru.offset, predictor)
    return MpcController(horizon, pred,
                         interval_function(model, sc.period_s, m.steps_per_interval),
                         sc.delay_periods, STATE_NAMES, limiter, interval_inputs)


def mpc_law(cfg, sc, compile=False):
    """The file's MPC as a law of the loop engine (the real-time iteration, ``control/rti_law.py``)."""
    from .codegen import controller

    rti, limit = controller(cfg)
    step = interval_function(rti.model, sc.period_s, cfg.closed_loop.mpc.steps_per_interval)
    return RtiLaw(rti, step, limit, STATE_NAMES, sc.delay_periods, compile=compile)


def mpc_prediction_columns(cfg, sc, mru, law, predictor=None):
    """The MPC law's inputs per period: the file's predictor on the case's MRU record."""
    m = cfg.closed_loop.mpc
    pred = predictor_from_config(m, sc.period_s, (mru.position, mru.velocity), mru.measured, mru.offset, predictor)
    return prediction_columns(pred, interval_inputs, sc.periods, sc.delay_periods, law.layout.N)


def pid_controller(cfg, sc):
    p = cfg.closed_loop.pid
    return FeedforwardPid(parameters(cfg), sc.period_s, sc.delay_periods, cfg.target_depth,
                          sc.speed_max, sc.accel_max, kp=p.kp, ki=p.ki, kd=p.kd, speed_gain=p.speed_gain)


def open_loop_controller(cfg, sc, mru, solver=None, progress=False):
    """The drive optimised beforehand (module docstring), one row per period, and the run
    that made it."""
    nominal = dataclasses.replace(sc, plant_params=parameters(cfg), delay_periods=0)
    exact = dataclasses.replace(mru, measured=(mru.position, mru.velocity, mru.acceleration))
    planner = mpc_controller(cfg, nominal, exact, solver=solver, predictor="perfect")
    planned = run(nominal, planner, exact, progress=progress)
    return planned.drum_acceleration.reshape(1, -1), planned


def simulate(cfg, controller="mpc", solver=None, predictor=None, progress=False, mru=None, qp_solver=None,
             compiled=None, keep_record=False):
    """(run, summary) of one closed-loop simulation; ``compiled``: the MPC's generated
    phases (``control/compiled_mpc.py``); ``keep_record``: keep the MPC's inputs and commands per
    sample in ``run.controller_record``."""
    if controller not in CONTROLLERS:
        raise ValueError(f"controller {controller!r}: expected one of {', '.join(CONTROLLERS)}")
    sc = scenario(cfg)
    mru = mru or mru_record(cfg, sc)
    extra, drive = {}, None
    if controller == "mpc":
        ctrl = mpc_controller(cfg, sc, mru, solver, predictor, qp_solver, compiled)
        ctrl.record = ControllerRecord(ctrl.horizon.layout) if keep_record else None
        extra = {"solver": ctrl.horizon.solver_name, "predictor": ctrl.predictor.name,
                 "build_time_s": ctrl.horizon.build_time_s,
                 "horizon_intervals": ctrl.horizon.N}
    elif controller == "pid":
        ctrl = pid_controller(cfg, sc)
    elif controller == "idle":
        ctrl = Idle(1)
    else:
        drive, planned = open_loop_controller(cfg, sc, mru, solver, progress)
        ctrl = GivenCommand(1)
        extra = {"planned_on_nominal_plant": planned.metrics, "solver": solver or cfg.closed_loop.mpc.solver,
                 "planning_solve_time_s": float(planned.solve_times_s.sum())}
    result = run(sc, ctrl, mru, progress=progress, law_columns=drive, name=controller)
    result.controller_record = getattr(ctrl, "record", None)
    if controller == "mpc":
        result.steps = step_table(ctrl, sc.period_s)
    summary = {"controller": controller, **extra, **result.metrics,
               "wall_time_s": result.stats["wall_time_s"], "periods": result.stats["periods"],
               "delay_periods": sc.delay_periods, "plant": dataclasses.asdict(sc.plant_params)}
    if controller == "mpc":
        summary.update(solver_summary(ctrl))
    return result, summary


def trajectory_table(result):
    y = result.y
    return {"t_s": result.t, "load_z_m": y["load_z"], "load_x_m": y["load_x"], "pulley_z_m": result.pulley_z,
            "rope_speed_m_s": y["rope_speed"], "rope_acceleration_m_s2": y["rope_acceleration"],
            "rope_tension_N": y["rope_tension"], "drum_angle_rad": y["drum_angle"]}


def format_summary(s):
    lines = [controller_line(s),
             f"compensation efficiency {100 * s['efficiency']:.2f} % (load heave std "
             f"{100 * s['load_heave_std_m']:.2f} cm, pulley {100 * s['pulley_heave_std_m']:.1f} cm)",
             f"peak rope speed {s['peak_rope_speed_m_s']:.3g} m/s, acceleration "
             f"{s['peak_rope_acceleration_m_s2']:.3g} m/s^2, limits "
             f"{'VIOLATED' if s['limits_violated'] else 'kept'}"]
    return "\n".join(lines + solve_time_lines(s))


def plot(result, summary, path, window_s=60.0):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = result.t
    late = t >= max(summary["settle_s"], t[-1] - window_s)
    fig, ax = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    y = result.y
    ax[0].plot(t[late], result.pulley_z[late] - result.pulley_z.mean(), color="0.6", label="pulley heave")
    ax[0].plot(t[late], y["load_z"][late] - y["load_z"][late].mean(), color="C0", label="load heave")
    ax[0].set_ylabel("heave about the mean [m]")
    ax[0].legend(loc="upper right")
    ax[0].set_title(f"{summary['controller']}: compensation efficiency {100 * summary['efficiency']:.1f} %")
    ax[1].plot(t[late], y["rope_speed"][late], label="rope speed [m/s]")
    ax[1].plot(t[late], y["rope_acceleration"][late], label="rope acceleration [m/s^2]")
    ax[1].legend(loc="upper right", fontsize=8)
    ax[2].plot(t[late], y["rope_tension"][late] / 1e3, color="C3")
    ax[2].set_ylabel("rope tension [kN]")
    ax[2].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
