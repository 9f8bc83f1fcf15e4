"""Closed-loop heave compensation of the A-frame in an irregular sea.

The plant is the simplified A-frame (``models/aframe.py``) with its own parameters (the
controller's model is wrong on purpose: rope stiffness, load mass), moved by the exact
pulley kinematics of the vessel's 6-DOF motion, handed over per controller period as a
Hermite curve (``motion/pulley_input.py``). One period: the controller gets the
measurements of ``delay`` periods ago and returns the drum acceleration, held while RK4
integrates the plant over ``substeps`` fine steps.

The motion reference unit has run before the operation starts (``history_s``), so a
predictor has data to fit at t = 0; its position channel carries white noise of
``mru_noise`` (white, seeded; m, m/s and m/s^2 on the position, velocity and
acceleration channels).

Compensation efficiency: 1 - std(load heave) / std(pulley heave) over <settle_s, end>.
"""
import time
from dataclasses import dataclass, field

import numpy as np

from ..models.aframe import STATE_NAMES, aframe_model
from ..motion.irregular import point_kinematics
from ..motion.pulley_input import PulleyInput, interval_inputs
from .closed_loop import period_step_function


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


def plant_model(scenario):
    return aframe_model(scenario.plant_params, PulleyInput(scenario.plant_params.pulley, scenario.period_s))


def run(scenario, controller, mru=None, progress=False):
    """Simulate ``controller`` (``step(k, measured) -> drum acceleration``) on the plant."""
    mru = MruRecord.of(scenario) if mru is None else mru
    plant = plant_model(scenario)
    T, S, n, d = scenario.period_s, scenario.substeps, scenario.periods, scenario.delay_periods
    step = period_step_function(plant, T, S)
    o = mru.offset
    inputs = interval_inputs(mru.position[o:o + n + 1], mru.velocity[o:o + n + 1])
    fixed = np.asarray(plant.param_values[:3], dtype=float)
    x = np.asarray(plant.x0, dtype=float).copy()
    X = np.empty((plant.nx, n * S + 1))
    U = np.empty(n)
    seen = []
    names = STATE_NAMES
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=n, desc=f"closed loop ({controller.name})", unit="step", leave=False)
    start = time.perf_counter()
    for k in range(n):
        j = o + k
        measured = dict(zip(names, x.tolist()))
        for kind, record in zip(("", "v", "a"), mru.measured):
            measured.update({f"pulley_{kind}{axis}": record[j, i] for i, axis in enumerate("xyz")})
        seen.append(measured)
        u = float(controller.step(k, seen[max(k - d, 0)]))
        xf, xs = step(0.0, x, u, np.r_[fixed, inputs[:, k]])
        X[:, k * S:(k + 1) * S] = np.asarray(xs)
        U[k] = u
        x = np.asarray(xf).ravel()
        if not np.all(np.isfinite(x)):
            raise FloatingPointError(f"closed loop ({controller.name}) diverged at t = {(k + 1) * T:.6g} s")
        if bar is not None:
            bar.update(1)
    if bar is not None:
        bar.close()
    wall = time.perf_counter() - start
    X[:, -1] = x
    t = np.arange(n * S + 1) * (T / S)
    tau = np.tile(np.arange(S) * (T / S), n)
    tau = np.r_[tau, T]
    P = np.repeat(np.vstack([np.repeat(fixed.reshape(-1, 1), n, axis=1), inputs]), S, axis=1)
    P = np.hstack([P, P[:, -1:]])
    Uf = np.r_[np.repeat(U, S), U[-1]]
    N = t.size
    Y = np.asarray(plant.outputs.map(N)(tau.reshape(1, -1), X, Uf.reshape(1, -1), P))
    y = {name: Y[i] for i, name in enumerate(plant.output_names)}
    pulley_z = point_kinematics(scenario.motion, t, scenario.plant_params.pulley)[0][:, 2]
    metrics = heave_metrics(scenario, t, y, pulley_z)
    times = np.asarray(getattr(getattr(controller, "horizon", None), "solve_times", []), dtype=float)
    return HeaveRun(controller.name, t, y, pulley_z, U, metrics, times,
                    {"wall_time_s": wall, "periods": n, "substeps": S})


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
