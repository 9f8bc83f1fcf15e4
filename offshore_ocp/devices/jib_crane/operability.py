"""The jib crane's operability cases: one realisation of one sea with one controller holding
the load still.

``idle`` (the drives at rest) and ``pid`` (:class:`~offshore_ocp.devices.jib_crane.feedforward.IkFeedforwardPid`,
written symbolically in ``symbolic_feedforward.py``) run as one compiled loop Function per
controller and duration, mapped over a batch of cases; ``mpc`` runs the receding horizon
of ``ocp simulate``. Every case sees the plant, the MRU record (noise, complementary
filter) and the sea of ``ocp simulate`` with the case's Hs, Tp, heading and seed, for
``operability.duration_s``.

The statistics are taken at the controller's samples over <settle_s, end>: the load's
error from its rest position r_L0 (RMS per axis and in 3D, the largest 3D distance), its
heave about the mean (std, significant amplitude 2 sigma, the most probable maximum over
``operability.mpm_duration_s``, Rayleigh) and its horizontal motion about the mean (the
std of the horizontal distance, sqrt(var x + var y)); the rope tension against the static
one (m_L g of the plant's load); the drives' peaks (rope speed, element rates and angle)
and the time any drive sat within 0.1 % of its rate or acceleration limit. ``solver_failures``
counts, over the whole run, the MPC's failed solves or the PID's IK Newton iterates that
were not finite (the last IK solution kept); 0 for idle.
"""
import json
import math
import time

import numpy as np

from ...analysis.cases import batch_controller, with_sea_state
from ...analysis.loop_cache import LoopCache
from ...analysis.statistics import response_statistics
from ...control.compiled_fed_loop import SymbolicIdle
from ...control.loop_engine import loop_engine, run_compiled
from ...motion.dof_input import DofInput, interval_inputs
from .model import PARAM_NAMES, STATE_NAMES, rest_geometry
from .operability_names import COMPILED, CONTROLLERS, STATISTICS  # noqa: F401  (the device's protocol)
from .problem import parameters
from .simulate import DRIVES, closed_loop_limits, models, mpc_law, mpc_prediction_columns, pid_gains, record, simulate
from .symbolic_feedforward import SENSORS, SymbolicIkFeedforwardPid
from .symbolic_limiter import SymbolicLimiter

LIMIT_TOLERANCE = 1e-3
_LOOPS = LoopCache(4)               # compiled loops of this process, by what they depend on


def _law(cfg, controller, nominal):
    if controller == "idle":
        return SymbolicIdle(3)
    if controller == "mpc":
        return mpc_law(cfg, compile=True)
    c, g = cfg.closed_loop, cfg.closed_loop.pid
    return SymbolicIkFeedforwardPid(nominal, DofInput(c.period_s), c.period_s, _delay(cfg),
                                    SymbolicLimiter(cfg, nominal), pid_gains(cfg), g.z_filter_rad_s,
                                    g.servo_bandwidth_rad_s)


def _delay(cfg):
    return int(round(cfg.closed_loop.delay_s / cfg.closed_loop.period_s))


def _periods(cfg):
    return int(round(cfg.closed_loop.duration_s / cfg.closed_loop.period_s))


def _loop(cfg, controller, n):
    """(compiled loop, plant) of ``controller`` for the file's crane and ``n`` periods."""
    key = json.dumps([cfg.model_dump(mode="json", exclude={"vessel", "operability"}), controller, n],
                     sort_keys=True)
    return _LOOPS.get(key, lambda: _build(cfg, controller, n))


def _build(cfg, controller, n):
    _, plant, nominal, _ = models(cfg)
    c = cfg.closed_loop
    law = _law(cfg, controller, nominal)
    engine = loop_engine(plant, law, c.period_s, c.substeps, STATE_NAMES, len(DofInput.names), SENSORS, _delay(cfg))
    return engine, engine.run_function(n), plant, law


def _case_data(cfg, plant, law):
    """The plant's start and the loop's columns of one case (its motion inputs, the MRU's
    channels and, for the MPC, its predictions), as ``ocp simulate`` makes them."""
    n, rec = _periods(cfg), record(cfg)
    o = rec.offset
    inputs = interval_inputs(rec.values[o:o + n + 1], rec.rates[o:o + n + 1])
    parts = [inputs, rec.measured[0][o:o + n].T, rec.measured[1][o:o + n].T]
    if getattr(law, "n_inputs", 0):
        parts.append(mpc_prediction_columns(cfg, rec, law))
    x0 = np.asarray(plant.rest.start_state(inputs[:, 0])).ravel()
    return x0, np.vstack(parts)


def statistics(cfg, y, solver_failures=0):
    """The case's statistics from the outputs ``y`` (by name) at the controller samples."""
    c, op = cfg.closed_loop, cfg.operability
    nominal = parameters(cfg)
    r_L0 = rest_geometry(nominal, DofInput(c.period_s))[1]        # the plant's too: it is geometry
    t = np.arange(y["load_x"].size) * c.period_s
    late = t >= c.settle_s - 1e-9
    load = np.vstack([y["load_x"], y["load_y"], y["load_z"]])[:, late]
    error = load - r_L0.reshape(3, 1)
    rms = np.sqrt((error ** 2).mean(axis=1))
    heave = response_statistics(t[late], load[2], op.mpm_duration_s)
    tension = y["rope_tension"][late] / 1e3
    static = nominal.load_mass * c.plant.load_mass_factor * nominal.gravity / 1e3     # the plant's m_L g
    limits, _ = closed_loop_limits(cfg, nominal)
    at_limit = np.zeros(int(late.sum()), dtype=bool)
    for (accel, rate), (rate_max, accel_max) in zip(DRIVES, limits):
        at_limit |= np.abs(y[rate][late]) >= rate_max * (1 - LIMIT_TOLERANCE)
        at_limit |= np.abs(y[accel][late]) >= accel_max * (1 - LIMIT_TOLERANCE)
    return {
        "rms_load_error_3d_m": float(np.sqrt((rms ** 2).sum())), "rms_load_error_x_m": float(rms[0]),
        "rms_load_error_y_m": float(rms[1]), "rms_load_error_z_m": float(rms[2]),
        "max_load_error_m": float(np.linalg.norm(error, axis=0).max()),
        "load_heave_std_m": heave["std"], "load_heave_significant_m": heave["significant_amplitude"],
        "load_heave_mpm_m": heave["most_probable_maximum"],
        "load_horizontal_std_m": float(math.sqrt(load[0].var() + load[1].var())),
        "static_rope_tension_kN": float(static), "min_rope_tension_kN": float(tension.min()),
        "max_rope_tension_kN": float(tension.max()),
        "min_rope_tension_fraction": float(tension.min() / static),
        "max_rope_tension_fraction": float(tension.max() / static),
        "peak_rope_speed_m_s": float(np.abs(y["rope_speed"][late]).max()),
        "peak_theta_rate_rad_s": float(np.abs(y["theta_rate"][late]).max()),
        "peak_gamma_rate_rad_s": float(np.abs(y["gamma_rate"][late]).max()),
        "peak_element_angle_rad": float(max(np.abs(y["theta"][late]).max(), np.abs(y["gamma"][late]).max())),
        "time_at_limits_s": float(np.count_nonzero(at_limit) * c.period_s),
        "solver_failures": float(solver_failures),
    }


def _run_compiled(cfg, cases):
    out = [None] * len(cases)
    configs = [with_sea_state(cfg, case, cfg.operability.duration_s) for case in cases]
    n = _periods(configs[0])
    engine, F, plant, law = _loop(cfg, cases[0].controller, n)
    data = [_case_data(c, plant, law) for c in configs]
    fixed = plant.param_values[:len(PARAM_NAMES)]
    acc0 = np.column_stack([engine.initial_acc(x0, law.initial_state(), fixed, col[:, 0]) for x0, col in data])
    start = time.perf_counter()
    outs = run_compiled(engine, acc0, fixed, [col for _, col in data], function=F)
    share = (time.perf_counter() - start) / len(cases)
    T = cfg.closed_loop.period_s
    for i, c in enumerate(configs):
        Y, _, LOG, X = engine.split(outs[i][1])
        bad = np.flatnonzero(~np.all(np.isfinite(X), axis=0))
        if bad.size:
            out[i] = {"error": f"the closed loop diverged at t = {bad[0] * T:.6g} s"}
            continue
        y = {name: Y[j] for j, name in enumerate(plant.output_names)}
        try:
            out[i] = {**statistics(c, y, _failures(law, LOG)), "run_time_s": share}
        except (ArithmeticError, ValueError) as err:
            out[i] = {"error": _one_line(err)}
    return out


def _failures(law, log):
    """The MPC's failed QPs, or the feedforward's Newton iterations that did not converge."""
    if law.log_names[:1] == ("qp_ok",):
        return int(np.count_nonzero(log[0] < 0.5))
    return log.sum() if log.shape[0] else 0


def compiles(cfg, controller):
    """Whether ``controller`` runs as a compiled loop: the drives idle, the feedforward + PID,
    and the MPC when it is the real-time iteration without a wall-clock step budget."""
    m = cfg.closed_loop.mpc
    return controller != "mpc" or (m.solver == "sqp-rti" and m.max_step_ms is None)


def _one_line(err):
    return str(err).splitlines()[0] if str(err) else type(err).__name__


def python_loop_case(cfg, case):
    """One case run by the Python loop of ``ocp simulate`` (``simulate()``): the mpc's cases,
    and the reference the compiled loops are tested against. Returns (statistics, outputs at
    the controller samples)."""
    c = with_sea_state(cfg, case, cfg.operability.duration_s)
    result, summary = simulate(c, case.controller)
    S, n = c.closed_loop.substeps, _periods(c)
    y = {name: np.asarray(v)[::S][:n] for name, v in result.y.items()}
    failures = summary.get("failed_solves", summary.get("newton_failures", 0))
    return statistics(c, y, failures), y


def _run_python(cfg, case):
    start = time.perf_counter()
    try:
        stats, _ = python_loop_case(cfg, case)
    except (ArithmeticError, RuntimeError, ValueError) as err:
        return {"error": _one_line(err)}
    return {**stats, "run_time_s": time.perf_counter() - start}


def run_cases(cfg, cases):
    """The statistics of each case (all of one controller), in order (``analysis/cases.py``)."""
    if compiles(cfg, batch_controller(cases, CONTROLLERS)):
        return _run_compiled(cfg, cases)
    return [_run_python(cfg, c) for c in cases]
