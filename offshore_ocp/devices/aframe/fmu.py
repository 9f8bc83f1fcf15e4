"""``ocp export-fmu`` for the A-frame: the heave compensator and the plant of ``ocp simulate``
as FMU components (``fmu/discrete.py``).

Controller (``pid``): the feedforward + PID of ``heave_pid.py`` with its delay and limiter;
inputs the plant's states and the MRU channels it reads; output the drum acceleration;
parameters the gains, the depth target and the drive limits (the derivative gain stays
as the file has it: whether the law has a derivative term is its structure).

MPC (``mpc``): the real-time iteration of ``simulate.mpc_law`` with its motion prediction as
inputs (``fmu/predicted_motion.py``), and a third component, the file's predictor run on the
file's MRU record at export and replayed, so that the three connect as ``ocp simulate``'s loop.

Plant: the file's plant (``closed_loop.plant`` mismatch) in the file's sea, the pulley's
exact motion and the MRU's noisy channels per period as ``ocp simulate`` makes them, for
``closed_loop.duration_s``; input the drum acceleration; outputs the measured channels, the
rope's tension, speed and acceleration and the pulley's exact position.
"""
import casadi as ca
import numpy as np

from ...control.loop_engine import loop_engine, run_compiled
from ...fmu.component import Component, Variable
from ...fmu.discrete import controller_functions, plant_functions, read_names, table_functions
from ...fmu.package import hpipm_link
from ...fmu.predicted_motion import PredictedMotionLaw, predicted_inputs
from ...motion.pulley_input import interval_inputs
from .heave_pid import FeedforwardPid
from .loop import plant_model
from .model import STATE_NAMES
from .problem import parameters
from .simulate import mpc_law, mru_record, scenario

SENSORS = tuple(f"pulley_{kind}{axis}" for kind in ("", "v", "a") for axis in "xyz")
CONTROLLERS = ("pid", "mpc")
PULLEY, PULLEY_RATES = ("pulley_x", "pulley_y", "pulley_z"), ("pulley_vx", "pulley_vy", "pulley_vz")
BIG = {"m": 1e4, "m/s": 1e2, "m/s2": 1e3, "rad": 1e6, "rad/s": 1e3, "rad/s2": 1e4, "N": 1e10, "N/m": 1e12}
UNITS = {"load_x": "m", "load_y": "m", "load_z": "m", "load_vx": "m/s", "load_vy": "m/s", "load_vz": "m/s",
         "drum_angle": "rad", "drum_speed": "rad/s", "drum_acceleration": "rad/s2",
         "rope_tension": "N", "rope_tension_raw": "N", "rope_stretch": "m", "rope_stiffness": "N/m",
         "rope_speed": "m/s", "rope_acceleration": "m/s2",
         **{f"pulley_{a}": "m" for a in "xyz"}, **{f"pulley_v{a}": "m/s" for a in "xyz"},
         **{f"pulley_a{a}": "m/s2" for a in "xyz"}, **{f"pulley_{a}_exact": "m" for a in "xyz"}}
DESCRIPTIONS = {"load_x": "load position (ship frame at rest: x aft, z up)", "load_vz": "load velocity, up",
                "drum_angle": "drum angle (positive hauls in)", "drum_speed": "drum speed",
                "drum_acceleration": "drum acceleration (the drive's command)",
                "rope_tension": "rope tension (tension only)", "rope_tension_raw": "rope spring-damper force",
                "pulley_x": "pulley position as the MRU measured it", "pulley_vx": "pulley velocity as measured",
                "pulley_ax": "pulley acceleration as measured", "pulley_x_exact": "pulley position, exact"}
PLANT_EXTRA = ("rope_tension", "rope_tension_raw", "rope_stretch", "rope_stiffness", "rope_speed",
               "rope_acceleration", "pulley_x", "pulley_y", "pulley_z")


def _describe(name):
    base = name[:-1] + "x" if name[-1] in "yz" and name[:-1] + "x" in DESCRIPTIONS else name
    return DESCRIPTIONS.get(name, DESCRIPTIONS.get(base, name.replace("_", " ")))


def _variable(name, start=0.0):
    if name.startswith("predicted_"):
        channel = name[len("predicted_"):].rsplit("_", 1)[0]
        unit = UNITS[channel]
        return Variable(name, unit, f"{_describe(channel)}: predicted, sample {name.rsplit('_', 1)[1]} of the "
                                    "prediction made now", float(start), -BIG[unit], BIG[unit])
    unit = UNITS[name]
    return Variable(name, unit, _describe(name), float(start), -BIG[unit], BIG[unit])


def _tunables(cfg, sc):
    p = cfg.closed_loop.pid
    return (Variable("kp", "1/s", "rope-speed correction per depth error", p.kp, 0.0, 1e3),
            Variable("ki", "1/s2", "integral gain of the depth error", p.ki, 0.0, 1e3),
            Variable("speed_gain", "1/s", "drum acceleration per drum-speed error", p.speed_gain, 0.0, 1e4),
            Variable("target_depth", "m", "the load's target height (z up)", cfg.target_depth, -1e4, 1e4),
            Variable("rope_speed_max", "m/s", "the drive's rope speed limit", sc.speed_max, 0.0, 1e2),
            Variable("rope_acceleration_max", "m/s2", "the drive's rope acceleration limit", sc.accel_max, 0.0, 1e3))


def pid_law(cfg, sc, par=None):
    """The file's feedforward + PID; ``par``: symbols of the tunables (in ``_tunables``' order)."""
    p = cfg.closed_loop.pid
    law = FeedforwardPid(parameters(cfg), sc.period_s, sc.delay_periods, cfg.target_depth,
                         sc.speed_max, sc.accel_max, kp=p.kp, ki=p.ki, kd=p.kd, speed_gain=p.speed_gain)
    if par is not None:
        law.kp, law.ki, law.speed_gain, law.target = par[0], par[1], par[2], par[3]
        law.speed_max, law.accel_max = par[4] / law.r, par[5] / law.r
    return law


def sea_table(cfg, sc, plant):
    """The plant's columns of periods 0 .. n (n = the file's periods): the pulley's motion
    inputs of each period, then the MRU's channels as measured at its start."""
    mru = mru_record(cfg, sc)
    n, o = sc.periods, mru.offset
    inputs = interval_inputs(mru.position[o:o + n + 2], mru.velocity[o:o + n + 2])
    sensors = np.vstack([record[o:o + n + 1].T for record in mru.measured])
    return np.vstack([inputs, sensors])


def plant_component(cfg, name):
    sc = scenario(cfg)
    plant = plant_model(sc)
    ni = len(plant.p) - 3
    extra = [n for n in PLANT_EXTRA]
    ident = f"{name}_plant"
    init, step, ns = plant_functions(ident, plant, sc.period_s, sc.substeps, STATE_NAMES, len(SENSORS), ni,
                                     plant.param_values[:3], plant.x0, extra)
    table = sea_table(cfg, sc, plant)
    out_names = [*STATE_NAMES, *SENSORS, *[n + "_exact" if n in SENSORS else n for n in extra]]
    _, y0 = init(np.zeros(plant.nu), [], table[:, 0])
    outputs = tuple(_variable(n) for n in out_names)
    return Component(ident, f"{cfg.name}: the A-frame plant in the file's sea (RK4, {sc.substeps} substeps "
                            f"per {sc.period_s} s)", sc.period_s, (_variable("drum_acceleration"),), outputs, (),
                     init, step, ns, table, notes={"initial_outputs": dict(zip(out_names, np.asarray(y0).ravel()))})


def mpc_component(cfg, name, initial):
    """The MPC as sqp-rti (``simulate.mpc_law``) with its prediction as inputs."""
    sc = scenario(cfg)
    law = PredictedMotionLaw(mpc_law(cfg, sc), sc.period_s, PULLEY, PULLEY_RATES)
    names = STATE_NAMES + law.names
    ident = f"{name}_controller"
    init, step, ns = controller_functions(ident, law, names, ca.MX.sym("parameters", 0), sc.period_s,
                                          sc.delay_periods)
    qp = law.law.layout
    inputs = tuple(_variable(n, initial.get(n, 0.0)) for n in names)
    return Component(ident, f"{cfg.name}: the MPC as sqp-rti on hpipm ({qp.N} intervals of {sc.period_s} s), "
                            f"its prediction as inputs, delay {sc.delay_periods} period(s)", sc.period_s, inputs,
                     (_variable("drum_acceleration"),), (), init, step, ns, None, output_variability="discrete",
                     link=hpipm_link(), notes={"qp_solver": "hpipm", "prediction": law})


def controller_component(cfg, name, controller="pid", initial=None):
    """The controller FMU's component; ``initial``: the plant's outputs at t = 0 by name
    (the inputs' start values)."""
    if controller not in CONTROLLERS:
        raise ValueError(f"--controller {controller}: the A-frame's controller FMU holds {', '.join(CONTROLLERS)}")
    initial = initial or {}
    if controller == "mpc":
        if cfg.closed_loop.mpc.qp_solver not in (None, "hpipm"):
            raise ValueError(f"closed_loop.mpc.qp_solver: {cfg.closed_loop.mpc.qp_solver}: the MPC's FMU "
                             "links hpipm")
        return mpc_component(cfg, name, initial)
    sc = scenario(cfg)
    tunables = _tunables(cfg, sc)
    par = ca.SX.sym("parameters", len(tunables))
    law = pid_law(cfg, sc, par)
    names = read_names(pid_law(cfg, sc), STATE_NAMES + SENSORS, law.n_state, ca.SX)
    ident = f"{name}_controller"
    init, step, ns = controller_functions(ident, law, names, par, sc.period_s, sc.delay_periods)
    inputs = tuple(_variable(n, initial.get(n, 0.0)) for n in names)
    return Component(ident, f"{cfg.name}: feedforward + PID heave compensation, delay {sc.delay_periods} "
                            f"period(s) of {sc.period_s} s", sc.period_s, inputs, (_variable("drum_acceleration"),),
                     tunables, init, step, ns, None, output_variability="discrete")


def predictor_component(cfg, name):
    """The file's predictor run on the file's MRU record at export, replayed: at t_k the
    prediction made at sample k (the MPC's FMU's prediction inputs)."""
    sc = scenario(cfg)
    table = predictions(cfg, sc.periods + 1)
    names = list(table)
    init, step, ns = table_functions(f"{name}_predictor", len(names))
    columns = np.vstack([table[n] for n in names])
    return Component(f"{name}_predictor", f"{cfg.name}: the {cfg.closed_loop.mpc.predictor} predictor's output on "
                                          "the file's MRU record, computed at export and replayed", sc.period_s, (),
                     tuple(_variable(n) for n in names), (), init, step, ns, columns,
                     notes={"initial_outputs": {n: float(table[n][0]) for n in names}})


def components(cfg, name, controller="pid"):
    """{instance name: Component} of the file: controller, plant and, for the MPC, the
    replay of its predictor."""
    if controller not in CONTROLLERS:
        raise ValueError(f"--controller {controller}: the A-frame's controller FMU holds {', '.join(CONTROLLERS)}")
    parts = {"plant": plant_component(cfg, name)}
    if controller == "mpc":
        parts["predictor"] = predictor_component(cfg, name)
    initial = {k: v for c in parts.values() for k, v in c.notes["initial_outputs"].items()}
    return {"controller": controller_component(cfg, name, controller, initial), **parts}


def predictions(cfg, periods):
    """The MPC FMU's prediction inputs per sample (by name, arrays over the samples): what the
    file's predictor gives at each sample j from the MRU record, ``predict(j, delay + N)``."""
    from ...control.prediction import predictor_from_config
    sc = scenario(cfg)
    law = PredictedMotionLaw(mpc_law(cfg, sc), sc.period_s, PULLEY, PULLEY_RATES)
    mru, m = mru_record(cfg, sc), cfg.closed_loop.mpc
    predictor = predictor_from_config(m, sc.period_s, (mru.position, mru.velocity), mru.measured, mru.offset)
    return predicted_inputs(predictor, law, periods)


def reference_run(cfg, periods, controller="pid"):
    """The loop engine's run of the file's controller and plant over ``periods`` (compiled,
    as ``ocp operability`` runs it): (engine, Y, U, X, measured sensor channels)."""
    from .simulate import mpc_prediction_columns
    sc = scenario(cfg)
    plant = plant_model(sc)
    law = pid_law(cfg, sc) if controller == "pid" else mpc_law(cfg, sc)
    engine = loop_engine(plant, law, sc.period_s, sc.substeps, STATE_NAMES, len(plant.p) - 3, SENSORS,
                         sc.delay_periods)
    columns = sea_table(cfg, sc, plant)[:, :periods]
    sensors = columns[len(plant.p) - 3:]
    if controller == "mpc":
        columns = np.vstack([columns, mpc_prediction_columns(cfg, sc, mru_record(cfg, sc), law)[:, :periods]])
    fixed = plant.param_values[:3]
    acc0 = engine.initial_acc(plant.x0, law.initial_state(), fixed, columns[:, 0])
    (acc, out), = run_compiled(engine, acc0, fixed, [columns])
    Y, U, _, X = engine.split(out)
    return engine, Y, U, X, sensors
