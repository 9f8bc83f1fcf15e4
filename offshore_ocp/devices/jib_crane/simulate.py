"""``ocp simulate`` for the jib crane: the MPC holding the load still in three directions
with its three drives (drum, theta, gamma) against a plant that differs from its model,
in the file's sea (``closed_loop`` keys; the same loop as the A-frame's).

The controller's model and the plant are the jib crane of ``model.py`` fed the vessel's
six DOFs per period (``motion/dof_input.py``), the plant from the exact motion, the
controller from a predictor (``closed_loop.mpc.predictor``, or perfect preview) on the MRU
record, delayed, noisy and filtered. Controllers: ``mpc``, ``pid`` (the
quasi-static IK on the measured deck motion as feedforward + one PID per loop axis,
``pid.py``), ``open-loop`` (planned with the sea known on the nominal plant, replayed
without feedback, as for the A-frame) and ``idle`` (drives at rest, the reference). Every
run goes through the loop engine (``closed_loop.py``): the idle drives, the feedforward +
PID and the replayed drive are laws in CasADi operations; the MPC, its solver timed and
read after every step, is called from Python between the engine's periods.
Every command passes the drives' limiter (``limiter.py``: rates, accelerations and the
element's angle). The document's own feedback loop (10.3.5), with its drive functions
known beforehand, runs on its own plant in ``benchmarks/jib_closed_loop.py``.

Metric: the RMS of the load's deviation from its rest position, per axis and in 3D, over
<settle_s, end>, and its ratio to the idle run's.
"""
import dataclasses
from dataclasses import dataclass

import casadi as ca
import numpy as np

from ...control.command_laws import GivenCommand, Idle
from ...control.compiled_mpc import ControllerRecord
from ...control.mpc import horizon_from_config, interval_function
from ...control.mpc_controller import MpcController
from ...control.mru_filter import complementary_filter
from ...control.prediction import predictor_from_config
from ...control.report import controller_line, solve_time_lines, solver_summary, step_table
from ...control.rti_law import RtiLaw, prediction_columns
from ...motion.dof_input import NAMES, DofInput, interval_inputs
from ...motion.irregular import dof_kinematics
from ...motion.vessel import vessel_motion
from .closed_loop import delay_periods, periods, run
from .gains import LoopGains
from .limiter import DriveLimiter, drive_limits
from .model import STATE_NAMES, jib_crane_model
from .pid import FeedforwardPid
from .problem import parameters

CONTROLLERS = ("mpc", "pid", "open-loop", "idle")
DRIVES = (("drum_acceleration", "drum_speed"), ("theta_acceleration", "theta_rate"),
          ("gamma_acceleration", "gamma_rate"))


@dataclass
class JibRun:
    t: np.ndarray
    y: dict
    idle_y: dict
    solve_times_s: np.ndarray
    controller_record: object = None
    steps: dict | None = None


@dataclass
class DofRecord:
    """The six DOFs at the controller samples from -history: exact (values, rates) and as
    the controllers see them (``measured``: the MRU's noisy channels, the values through the
    complementary filter of ``closed_loop.mru_filter_s``)."""

    t: np.ndarray
    values: np.ndarray
    rates: np.ndarray
    measured: tuple
    offset: int


def record(cfg, margin_s=None):
    c = cfg.closed_loop
    T = c.period_s
    n_hist = int(round(c.history_s / T))
    margin = c.mpc.horizon_s + 10.0 if margin_s is None else margin_s
    n = n_hist + int(round(c.duration_s / T)) + int(round(margin / T)) + 1
    t = (np.arange(n) - n_hist) * T
    q, qd, _ = dof_kinematics(vessel_motion(cfg), t)
    values, rates = q.T, qd.T
    noise = c.mru_noise
    scale_v = np.r_[[noise.position_m] * 3, [noise.angle_rad] * 3]
    scale_r = np.r_[[noise.velocity_m_s] * 3, [noise.angle_rate_rad_s] * 3]
    sea = cfg.vessel.sea_state
    seed = sea.seed if sea is not None else 0
    # one stream per kind of channel, each drawn sample by sample: the noise of a sample is
    # the same however long the record is (the record's length follows the MPC's horizon)
    value_noise = np.random.default_rng(seed).normal(0.0, 1.0, values.shape)
    rate_noise = np.random.default_rng([seed, 1]).normal(0.0, 1.0, rates.shape)
    measured = (values + value_noise * scale_v, rates + rate_noise * scale_r)
    if c.mru_filter_s is not None:      # the values the controllers see: fused with the rates
        measured = (complementary_filter(measured[0], measured[1], T, c.mru_filter_s), measured[1])
    return DofRecord(t, values, rates, measured, n_hist)


def models(cfg):
    """(controller model, plant model, nominal parameters, plant parameters)."""
    c = cfg.closed_loop
    nominal = parameters(cfg)
    plant = dataclasses.replace(nominal, rope_EA=nominal.rope_EA * c.plant.rope_stiffness_factor,
                                load_mass=nominal.load_mass * c.plant.load_mass_factor)
    return (jib_crane_model(nominal, DofInput(c.period_s)), jib_crane_model(plant, DofInput(c.period_s)),
            nominal, plant)


def receding_horizon(cfg, model, params, solver=None, qp_solver=None, compiled=None):
    c, m = cfg.closed_loop, cfg.closed_loop.mpc
    w, y = m.weights, model.y
    r_L0 = model.rest.r_L0
    residual = ca.vertcat(
        (y["load_x"] - r_L0[0]) / w.load_position_m, (y["load_y"] - r_L0[1]) / w.load_position_m,
        (y["load_z"] - r_L0[2]) / w.load_position_m,
        y["drum_angle"] * params.drum_radius / w.rope_paid_out_m,
        y["theta"] / w.element_angle_rad, y["gamma"] / w.element_angle_rad,
        y["drum_acceleration"] * params.drum_radius / w.rope_acceleration_m_s2,
        y["theta_acceleration"] / w.element_acceleration_rad_s2,
        y["gamma_acceleration"] / w.element_acceleration_rad_s2)
    limits, angle = drive_limits(cfg, params)
    states = {rate: (-lim[0], lim[0]) for (_, rate), lim in zip(DRIVES, limits)}
    states.update({"theta": (-angle, angle), "gamma": (-angle, angle)})
    controls = {acc: (-lim[1], lim[1]) for (acc, _), lim in zip(DRIVES, limits)}
    N = int(round(m.horizon_s / c.period_s))
    return horizon_from_config(m, model, N, c.period_s, residual, NAMES, states, controls, solver, qp_solver,
                               compiled)


def limiter_for(cfg, params):
    """The drives' own limiter (``limiter.py``) on the model's state vector, in numbers."""
    limit = DriveLimiter(cfg, params).function()

    def limiter(x, u):
        return np.asarray(limit(x, u)).ravel()
    return limiter


def mpc_controller(cfg, rec, model, params, solver=None, predictor=None, delay=None, qp_solver=None,
                   compiled=None):
    m, c = cfg.closed_loop.mpc, cfg.closed_loop
    horizon = receding_horizon(cfg, model, params, solver, qp_solver, compiled)
    pred = predictor_from_config(m, c.period_s, (rec.values, rec.rates), rec.measured, rec.offset, predictor)
    d = int(round(c.delay_s / c.period_s)) if delay is None else delay
    limiter = limiter_for(cfg, params)
    if compiled is not None:                   # the generated limiter, as on the crane
        def limiter(x, u):
            return np.asarray(compiled["limit"](x, u)).ravel()
    return MpcController(horizon, pred, interval_function(model, c.period_s, m.steps_per_interval), d,
                         STATE_NAMES, limiter, interval_inputs)


def mpc_law(cfg, compile=False):
    """The file's MPC as a law of the loop engine (the real-time iteration, ``control/rti_law.py``)."""
    from .codegen import controller

    rti, limit = controller(cfg)
    c = cfg.closed_loop
    step = interval_function(rti.model, c.period_s, c.mpc.steps_per_interval)
    return RtiLaw(rti, step, limit, STATE_NAMES, int(round(c.delay_s / c.period_s)), compile=compile)


def mpc_prediction_columns(cfg, rec, law, predictor=None):
    """The MPC law's inputs per period: the file's predictor on the case's MRU record."""
    c = cfg.closed_loop
    pred = predictor_from_config(c.mpc, c.period_s, (rec.values, rec.rates), rec.measured, rec.offset, predictor)
    n, d = int(round(c.duration_s / c.period_s)), int(round(c.delay_s / c.period_s))
    return prediction_columns(pred, interval_inputs, n, d, law.layout.N)


def pid_gains(cfg):
    """The feedforward + PID's loop gains by axis (z, radial, tangential), from ``closed_loop.pid``."""
    g = cfg.closed_loop.pid
    horizontal = LoopGains(g.horizontal_kp, g.horizontal_ki, g.horizontal_kd)
    return {"z": LoopGains(g.z_kp, g.z_ki), "radial": horizontal, "tangential": horizontal}


def pid_law(cfg, params):
    """The file's feedforward + PID (``pid.py``) for the crane ``params`` (the nominal one)."""
    c, g = cfg.closed_loop, cfg.closed_loop.pid
    return FeedforwardPid(params, DofInput(c.period_s), c.period_s, delay_periods(cfg), DriveLimiter(cfg, params),
                          pid_gains(cfg), g.z_filter_rad_s, g.servo_bandwidth_rad_s)


def metrics(cfg, plant, t, y, idle=None):
    late = t >= cfg.closed_loop.settle_s - 1e-9
    r_L0 = plant.rest.r_L0
    dev = np.vstack([y["load_x"], y["load_y"], y["load_z"]])[:, late] - r_L0.reshape(3, 1)
    rms = np.sqrt((dev**2).mean(axis=1))
    out = {"rms_load_error_m": {"x": float(rms[0]), "y": float(rms[1]), "z": float(rms[2]),
                                "3d": float(np.sqrt((rms**2).sum()))},
           "max_load_error_m": float(np.linalg.norm(dev, axis=0).max()),
           "min_rope_tension_kN": float(y["rope_tension_raw"].min() / 1e3),
           "settle_s": cfg.closed_loop.settle_s}
    params = parameters(cfg)
    limits, angle = drive_limits(cfg, params)
    tol = 1e-9
    violated = False
    for (acc, rate), lim in zip(DRIVES, limits):
        violated |= bool(np.abs(y[rate]).max() > lim[0] * (1 + tol) or np.abs(y[acc]).max() > lim[1] * (1 + tol))
    violated |= bool(max(np.abs(y["theta"]).max(), np.abs(y["gamma"]).max()) > angle * (1 + tol))
    out["limits_violated"] = violated
    out["peak_rope_speed_m_s"] = float(np.abs(y["rope_speed"]).max())
    if idle is not None:
        out["error_ratio_to_idle"] = out["rms_load_error_m"]["3d"] / idle["rms_load_error_m"]["3d"]
    return out


def simulate(cfg, controller="mpc", solver=None, predictor=None, progress=False, rec=None, qp_solver=None,
             compiled=None, keep_record=False, loop="stepped"):
    """(run, summary) of one closed-loop simulation; ``compiled``: the MPC's generated
    phases (``control/compiled_mpc.py``); ``keep_record``: keep the MPC's inputs and commands per
    sample in ``run.controller_record``; ``loop``: the laws (idle, PID, replayed drive) run
    ``"stepped"`` from Python or ``"compiled"`` over the whole run, the same numbers; compiled,
    the real-time iteration's MPC (without a step budget) runs as a law too
    (:func:`compiled_mpc_law`), else the MPC is stepped between the engine's periods."""
    if controller not in CONTROLLERS:
        raise ValueError(f"controller {controller!r}: the jib crane takes one of {', '.join(CONTROLLERS)}")
    c = cfg.closed_loop
    drive_limits(cfg, parameters(cfg))          # before anything runs
    rec = rec or record(cfg)
    model, plant, nominal, plant_params = models(cfg)
    on_engine = loop == "compiled"
    idle_run = run(cfg, plant, rec, Idle(plant.nu), on_engine)
    t, _, y_idle, _, _ = idle_run
    idle = metrics(cfg, plant, t, y_idle)
    extra, ctrl, law, law_columns = {}, None, None, None
    if controller == "pid":
        law = pid_law(cfg, nominal)
        extra = {"gains": {a: law.gains[a].as_dict() for a in ("z", "radial", "tangential")},
                 "servo_bandwidth_rad_s": law.ws}
    elif controller == "mpc" and on_engine and compiled_mpc_law(cfg, solver, qp_solver, compiled, keep_record):
        law = mpc_law(cfg)
        law_columns = mpc_prediction_columns(cfg, rec, law, predictor)
        extra = {"solver": "sqp-rti", "predictor": predictor or c.mpc.predictor, "horizon_intervals": law.layout.N}
    elif controller == "mpc":
        ctrl = mpc_controller(cfg, rec, model, nominal, solver, predictor, qp_solver=qp_solver, compiled=compiled)
        ctrl.record = ControllerRecord(ctrl.horizon.layout) if keep_record else None
        extra = {"solver": ctrl.horizon.solver_name, "predictor": ctrl.predictor.name,
                 "build_time_s": ctrl.horizon.build_time_s, "horizon_intervals": ctrl.horizon.N}
    elif controller == "open-loop":
        law, law_columns, extra = open_loop_drive(cfg, rec, model, nominal, idle, solver, progress)
    if controller == "idle":                    # the reference run is the result
        t, U, y, log, wall = idle_run
    else:
        t, U, y, log, wall = run(cfg, plant, rec, law or ctrl, on_engine, law_columns, progress)
    times = np.asarray(ctrl.horizon.solve_times if ctrl is not None else [], dtype=float)
    result = JibRun(t, y, y_idle, times, getattr(ctrl, "record", None),
                    step_table(ctrl, c.period_s) if ctrl is not None else None)
    summary = {"controller": controller, **extra, **metrics(cfg, plant, t, y, idle),
               "idle": idle, "wall_time_s": wall, "periods": U.shape[0], "delay_periods": delay_periods(cfg),
               "plant": dataclasses.asdict(plant_params)}
    if ctrl is not None:
        summary.update(solver_summary(ctrl))
    elif controller == "mpc":                   # the law's log: QP success, the command before the limiter
        summary.update({"failed_solves": int(np.count_nonzero(log[0] < 0.5)),
                        "largest_limiter_correction": float(np.abs(U.T - log[1:]).max())})
    elif controller == "pid":
        summary["newton_failures"] = int(log.sum())     # IK iterates not finite, the last kept
    return result, summary


def compiled_mpc_law(cfg, solver=None, qp_solver=None, compiled=None, keep_record=False):
    """Whether the MPC runs as a law of the loop engine: the file's real-time iteration
    without a wall-clock step budget, generated phases or a record of its inputs."""
    m = cfg.closed_loop.mpc
    return ((solver or m.solver) == "sqp-rti" and m.max_step_ms is None and qp_solver is None and compiled is None
            and not keep_record)


def open_loop_drive(cfg, rec, model, nominal, idle, solver=None, progress=False):
    """(law, its columns, summary entries) of the drive planned with the sea known: a
    perfect-preview MPC without delay or noise on the nominal plant, replayed on the real
    plant without feedback."""
    exact = dataclasses.replace(rec, measured=(rec.values, rec.rates))
    at_once = cfg.model_copy(update={"closed_loop": cfg.closed_loop.model_copy(update={"delay_s": 0.0})})
    planner = mpc_controller(at_once, exact, model, nominal, solver, "perfect", delay=0)
    t, U_plan, y_plan, _, _ = run(at_once, model, exact, planner, progress=progress)
    extra = {"planned_on_nominal_plant": metrics(cfg, model, t, y_plan, idle),
             "solver": solver or cfg.closed_loop.mpc.solver}
    return GivenCommand(model.nu), U_plan[:periods(cfg)].T, extra


def trajectory_table(result):
    y, t, idle = result.y, result.t, result.idle_y
    return {"t_s": t, "load_x_m": y["load_x"], "load_y_m": y["load_y"], "load_z_m": y["load_z"],
            "idle_load_x_m": idle["load_x"], "idle_load_y_m": idle["load_y"],
            "idle_load_z_m": idle["load_z"], "drum_angle_rad": y["drum_angle"],
            "theta_rad": y["theta"], "gamma_rad": y["gamma"], "rope_tension_N": y["rope_tension"]}


def format_summary(s):
    e = s["rms_load_error_m"]
    lines = [controller_line(s),
             f"RMS load error x / y / z: {100 * e['x']:.2f} / {100 * e['y']:.2f} / {100 * e['z']:.2f} cm "
             f"(drives idle: {100 * s['idle']['rms_load_error_m']['3d']:.1f} cm in 3D, "
             f"ratio {s.get('error_ratio_to_idle', 1.0):.3f}); limits "
             f"{'VIOLATED' if s['limits_violated'] else 'kept'}"]
    return "\n".join(lines + solve_time_lines(s))


def plot(result, summary, path, window_s=60.0):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t, y, idle = result.t, result.y, result.idle_y
    late = t >= max(summary["settle_s"], t[-1] - window_s)
    fig, ax = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    for i, axis in enumerate("xyz"):
        key = f"load_{axis}"
        ax[i].plot(t[late], idle[key][late] - idle[key][late].mean(), color="0.6", label="drives idle")
        ax[i].plot(t[late], y[key][late] - y[key][late].mean(), color=f"C{i}", label=summary["controller"])
        ax[i].set_ylabel(f"load {axis} about the mean [m]")
        ax[i].legend(loc="upper right", fontsize=8)
    ax[0].set_title(f"jib crane, {summary['controller']}: RMS load error ratio to idle "
                    f"{summary.get('error_ratio_to_idle', 1.0):.3f}")
    ax[2].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
