"""Closed-loop heave compensation of the A-frame in an irregular sea.

The plant is the simplified A-frame (``models/aframe.py``) with its own parameters (the
controller's model is wrong on purpose: rope stiffness, load mass), moved by the exact
pulley kinematics of the vessel's 6-DOF motion, handed over per controller period as a
Hermite curve (``motion/pulley_input.py``). One period of the loop engine
(``control/loop_engine.py``): the controller gets the measurements of ``delay`` periods
ago and returns the drum acceleration, held while RK4 integrates the plant over
``substeps`` fine steps. A law in CasADi operations (idle, the PID, a replayed drive)
runs compiled over the whole run; a controller in Python (the MPC) is stepped between
the engine's periods (``control/stepped_loop.py``).

The motion reference unit has run before the operation starts (``history_s``), so a
predictor has data to fit at t = 0; its position, velocity and acceleration channels
carry white noise of ``mru_noise`` (m, m/s, m/s^2; seeded by the sea's seed).

Compensation efficiency: 1 - std(load heave) / std(pulley heave) over <settle_s, end>.
"""
import time
from dataclasses import dataclass, field

import numpy as np

from ...control.loop_engine import loop_engine, run_compiled
from ...control.stepped_loop import run_controller, stepped_engine
from ...motion.irregular import point_kinematics
from ...motion.pulley_input import PulleyInput, interval_inputs
from .model import STATE_NAMES, aframe_model

SENSORS = tuple(f"pulley_{kind}{axis}" for kind in ("", "v", "a") for axis in "xyz")


@dataclass
class HeaveScenario:
    motion: object                 # VesselMotion (irregular sea)
    plant_params: object           # AFrameParameters of the plant
    duration_s: float = 600.0
    period_s: float = 0.1
    substeps: int = 10
    delay_periods: int = 1
    history_s: float = 120.0
    mru_noise: tuple = (0.01, 0.01, 0.02)
    seed: int = 0
    settle_s: float = 20.0
    speed_max: float = 2.5         # rope, m/s
    accel_max: float = 2.0         # rope, m/s^2

    @property
    def periods(self):
        return int(round(self.duration_s / self.period_s))

    @property
    def history_samples(self):
        return int(round(self.history_s / self.period_s))


@dataclass
class MruRecord:
    """Pulley kinematics at the controller samples from -history to the end + margin:
    exact (position, velocity, acceleration) and as measured (with noise)."""

    t: np.ndarray
    position: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    measured: tuple                # (position, velocity, acceleration) with noise
    offset: int                    # index of t = 0

    @classmethod
    def of(cls, scenario, margin_s=30.0):
        T = scenario.period_s
        n_hist = scenario.history_samples
        n = n_hist + scenario.periods + int(round(margin_s / T)) + 1
        t = (np.arange(n) - n_hist) * T
        r, v, a = point_kinematics(scenario.motion, t, scenario.plant_params.pulley)
        rng = np.random.default_rng(scenario.seed)
        measured = tuple(q + rng.normal(0.0, s, q.shape) for q, s in zip((r, v, a), scenario.mru_noise))
        return cls(t, r, v, a, measured, n_hist)


@dataclass
class HeaveRun:
    controller: str
    t: np.ndarray
    y: dict
    pulley_z: np.ndarray
    drum_acceleration: np.ndarray  # per period
    metrics: dict
    solve_times_s: np.ndarray = field(default_factory=lambda: np.zeros(0))
    stats: dict = field(default_factory=dict)
    controller_record: object = None     # the MPC's inputs and commands per sample, when asked
    steps: dict | None = None            # the MPC's figures per step (control/report.py: step_table)


def plant_model(scenario):
    return aframe_model(scenario.plant_params, PulleyInput(scenario.plant_params.pulley, scenario.period_s))


def mru_columns(scenario, mru):
    """The loop's columns of every period from the MRU record: the plant's motion inputs
    (the pulley's exact kinematics as Hermite data) and the MRU's noisy channels
    (``SENSORS``), as two matrices."""
    n, o = scenario.periods, mru.offset
    inputs = interval_inputs(mru.position[o:o + n + 1], mru.velocity[o:o + n + 1])
    sensors = np.vstack([record[o:o + n].T for record in mru.measured])
    return inputs, sensors


def engine_for(scenario, plant, law=None, fine=False):
    """The loop engine of ``law`` on ``plant`` for the scenario (its states and the MRU's
    channels measured, ``delay_periods`` old); without a law, the engine stepped around a
    controller in Python."""
    args = (plant, scenario.period_s, scenario.substeps, STATE_NAMES, len(plant.p) - 3, SENSORS,
            scenario.delay_periods)
    return stepped_engine(*args, fine=fine) if law is None else loop_engine(args[0], law, *args[1:], fine=fine)


def run(scenario, controller, mru=None, progress=False, law_columns=None, name=None):
    """Simulate ``controller`` on the plant through the loop engine: a law in CasADi
    operations (``control/loop_engine.py``; ``law_columns``: its inputs per period) as one
    compiled run, anything else a :class:`~offshore_ocp.control.controller.Controller`
    stepped from Python between the engine's periods (``control/stepped_loop.py``)."""
    mru = MruRecord.of(scenario) if mru is None else mru
    plant = plant_model(scenario)
    inputs, sensors = mru_columns(scenario, mru)
    fixed = np.asarray(plant.param_values, float)[:len(plant.p) - inputs.shape[0]]
    name = name or getattr(controller, "name", "controller")
    sc = scenario
    if hasattr(controller, "step"):
        engine = engine_for(sc, plant, controller, fine=True)
        columns = np.vstack([inputs, sensors] + ([] if law_columns is None else [law_columns]))
        acc0 = engine.initial_acc(plant.x0, controller.initial_state(), fixed, columns[:, 0])
        start = time.perf_counter()
        ((acc, out),) = run_compiled(engine, acc0, fixed, [columns])
        wall = time.perf_counter() - start
    else:
        engine = engine_for(sc, plant, fine=True)
        acc, out, wall = run_controller(engine, plant.x0, fixed, np.vstack([inputs, sensors]), controller, name,
                                        progress)
    t, X, U, y = engine.fine_outputs(plant, out, acc, fixed, inputs)
    bad = np.flatnonzero(~np.all(np.isfinite(X), axis=0))
    if bad.size:                               # a compiled run (a stepped one stops there)
        raise FloatingPointError(f"closed loop ({name}) diverged at t = {t[bad[0]]:.6g} s")
    pulley_z = point_kinematics(sc.motion, t, sc.plant_params.pulley)[0][:, 2]
    metrics = heave_metrics(sc, t, y, pulley_z)
    times = np.asarray(getattr(getattr(controller, "horizon", None), "solve_times", []), dtype=float)
    return HeaveRun(name, t, y, pulley_z, U[:, 0], metrics, times,
                    {"wall_time_s": wall, "periods": sc.periods, "substeps": sc.substeps})


def heave_metrics(scenario, t, y, pulley_z):
    late = t >= scenario.settle_s - 1e-9
    load = y["load_z"][late]
    pz = pulley_z[late]
    speed = np.abs(y["rope_speed"]).max()
    accel = np.abs(y["rope_acceleration"]).max()
    tol = 1e-9
    return {
        "efficiency": float(1.0 - load.std() / pz.std()),
        "load_heave_std_m": float(load.std()), "pulley_heave_std_m": float(pz.std()),
        "load_heave_max_m": float(np.abs(load - load.mean()).max()),
        "peak_rope_speed_m_s": float(speed), "peak_rope_acceleration_m_s2": float(accel),
        "limits_violated": bool(speed > scenario.speed_max * (1 + tol)
                                or accel > scenario.accel_max * (1 + tol)),
        "min_rope_tension_kN": float(y["rope_tension_raw"].min() / 1e3),
        "settle_s": scenario.settle_s,
    }
