"""The A-frame's operability cases: one realisation of one sea with one heave compensator.

``idle`` (the drum at rest), ``pid`` (``heave_pid.py``) and the ``mpc`` as the real-time
iteration (``control/rti_law.py``) run as one compiled loop Function per controller and
duration, mapped over a batch of cases; an MPC that cannot be a Function (another solver,
a step budget) runs as in ``ocp simulate``, stepped from Python. Every
case sees the plant, the MRU noise and the sea of ``ocp simulate`` with the case's Hs, Tp,
heading and seed, for ``operability.duration_s``.

The statistics are taken at the controller's samples over <settle_s, end>: the load's
heave about its mean (std, significant amplitude 2 sigma, mean zero up-crossing period and
the most probable maximum over ``operability.mpm_duration_s``, Rayleigh), the compensation
efficiency 1 - std(load heave) / std(pulley heave), the rope tension against the static
one (m_L g of the plant's load), the drive's peaks (rope speed, acceleration and power
tension x rope speed) and the time it sat within 0.1 % of its speed or acceleration limit.
"""
import json
import time

import numpy as np

from ...analysis.cases import batch_controller, with_sea_state
from ...analysis.loop_cache import LoopCache
from ...analysis.statistics import response_statistics
from ...control.command_laws import Idle
from ...control.loop_engine import run_compiled
from .loop import engine_for, mru_columns, plant_model
from .operability_names import COMPILED, CONTROLLERS, STATISTICS  # noqa: F401  (the device's protocol)
from .simulate import mpc_law, mpc_prediction_columns, mru_record, pid_controller, scenario, simulate

LIMIT_TOLERANCE = 1e-3
_LOOPS = LoopCache(4)               # compiled loops of this process, by what they depend on


def _law(cfg, controller, sc):
    if controller == "pid":
        return pid_controller(cfg, sc)
    if controller == "mpc":
        return mpc_law(cfg, sc, compile=True)
    return Idle(1)


def _build(cfg, controller, sc):
    plant = plant_model(sc)
    law = _law(cfg, controller, sc)
    engine = engine_for(sc, plant, law)
    return engine, engine.run_function(sc.periods), plant, law


def _loop(cfg, controller, sc):
    """The compiled loop of ``controller`` for the file's plant and the case's duration."""
    key = json.dumps([cfg.model_dump(mode="json", exclude={"vessel", "operability"}), controller,
                      sc.periods], sort_keys=True)
    return _LOOPS.get(key, lambda: _build(cfg, controller, sc))


def _case_data(cfg, sc, law=None):
    """The loop's columns of one case (the plant's motion inputs, the MRU's noisy channels
    and, for the MPC, its predictions), as ``ocp simulate`` makes them."""
    mru = mru_record(cfg, sc)
    parts = list(mru_columns(sc, mru))
    if getattr(law, "n_inputs", 0):
        parts.append(mpc_prediction_columns(cfg, sc, mru, law))
    return np.vstack(parts)


def statistics(cfg, sc, y, u, solver_failures=0):
    """The case's statistics from the outputs ``y`` (by name) and drum accelerations ``u`` at
    the controller samples."""
    op = cfg.operability
    t = np.arange(y["load_z"].size) * sc.period_s
    late = t >= sc.settle_s - 1e-9
    load, pulley = y["load_z"][late], y["pulley_z"][late]
    heave = response_statistics(t[late], load, op.mpm_duration_s)
    tension = y["rope_tension"][late] / 1e3
    static = sc.plant_params.load_mass * sc.plant_params.gravity / 1e3
    speed, accel = np.abs(y["rope_speed"]), np.abs(y["rope_acceleration"])
    at_limit = (speed >= sc.speed_max * (1 - LIMIT_TOLERANCE)) | (accel >= sc.accel_max * (1 - LIMIT_TOLERANCE))
    return {
        "load_heave_std_m": heave["std"], "load_heave_significant_m": heave["significant_amplitude"],
        "load_heave_mpm_m": heave["most_probable_maximum"], "load_heave_tz_s": heave["zero_upcrossing_period_s"],
        "load_heave_max_m": float(np.abs(load - load.mean()).max()),
        "pulley_heave_std_m": float(pulley.std()),
        "efficiency_pct": float(100.0 * (1.0 - load.std() / pulley.std())),
        "static_rope_tension_kN": float(static), "min_rope_tension_kN": float(tension.min()),
        "max_rope_tension_kN": float(tension.max()),
        "min_rope_tension_fraction": float(tension.min() / static),
        "max_rope_tension_fraction": float(tension.max() / static),
        "peak_rope_speed_m_s": float(speed.max()), "peak_rope_acceleration_m_s2": float(accel.max()),
        "peak_power_kW": float(np.abs(y["rope_tension"] * y["rope_speed"]).max() / 1e3),
        "time_at_limits_s": float(np.count_nonzero(at_limit) * sc.period_s),
        "solver_failures": float(solver_failures),
    }


def _run_compiled(cfg, cases):
    out = [None] * len(cases)
    configs = [with_sea_state(cfg, c, cfg.operability.duration_s) for c in cases]
    scenarios = [scenario(c) for c in configs]
    engine, F, plant, law = _loop(cfg, cases[0].controller, scenarios[0])
    columns = [_case_data(c, s, law) for c, s in zip(configs, scenarios)]
    fixed = plant.param_values[:3]
    acc0 = np.column_stack([engine.initial_acc(plant.x0, law.initial_state(), fixed, col[:, 0]) for col in columns])
    start = time.perf_counter()
    outs = run_compiled(engine, acc0, fixed, columns, function=F)
    share = (time.perf_counter() - start) / len(cases)
    for i, (c, sc) in enumerate(zip(configs, scenarios)):
        Y, U, LOG, X = engine.split(outs[i][1])
        bad = np.flatnonzero(~np.all(np.isfinite(X), axis=0))
        if bad.size:
            out[i] = {"error": f"the closed loop diverged at t = {bad[0] * sc.period_s:.6g} s"}
            continue
        y = {name: Y[j] for j, name in enumerate(plant.output_names)}
        failures = int(np.count_nonzero(LOG[0] < 0.5)) if law.log_names[:1] == ("qp_ok",) else 0
        out[i] = {**statistics(c, sc, y, U[0], failures), "run_time_s": share}
    return out


def _run_python(cfg, case):
    start = time.perf_counter()
    try:
        stats, _ = python_loop_case(cfg, case)
    except (FloatingPointError, RuntimeError, ValueError) as err:
        return {"error": str(err).splitlines()[0] if str(err) else type(err).__name__}
    return {**stats, "run_time_s": time.perf_counter() - start}


def compiles(cfg, controller):
    """Whether ``controller`` runs as a compiled loop: the drum idle, the PID, and the MPC
    when it is the real-time iteration without a wall-clock step budget."""
    m = cfg.closed_loop.mpc
    return controller != "mpc" or (m.solver == "sqp-rti" and m.max_step_ms is None)


def run_cases(cfg, cases):
    """The statistics of each case (all of one controller), in order (``analysis/cases.py``)."""
    if compiles(cfg, batch_controller(cases, CONTROLLERS)):
        return _run_compiled(cfg, cases)
    return [_run_python(cfg, c) for c in cases]


def python_loop_case(cfg, case):
    """One case run by ``ocp simulate``: the MPC's cases that cannot be compiled, and the
    reference the compiled cases are tested against. Returns (statistics, outputs at the
    controller samples)."""
    c = with_sea_state(cfg, case, cfg.operability.duration_s)
    result, summary = simulate(c, case.controller)
    sc = scenario(c)
    S = sc.substeps
    y = {name: np.asarray(v)[::S][:sc.periods] for name, v in result.y.items()}
    y["pulley_z"] = result.pulley_z[::S][:sc.periods]
    return statistics(c, sc, y, result.drum_acceleration, summary.get("failed_solves", 0)), y
