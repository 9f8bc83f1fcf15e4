"""``ocp export-fmu`` for the jib crane: the feedforward + PID or the MPC and the plant of
``ocp simulate`` as FMU components (``fmu/discrete.py``).

Controller (``pid``): ``pid.py``'s law (the quasi-static IK's feedforward,
the three loop PIDs, the servo law and the drives' limiter) with its delay; inputs the
plant's states it reads and the MRU's six DOFs and their rates as measured; outputs the
three drives' accelerations; parameters the loops' proportional gains (``z_kp``,
``horizontal_kp``). The integral and derivative gains stay as the file has them (whether a
loop has those terms is the law's structure).

MPC (``mpc``): the real-time iteration of ``simulate.mpc_law`` (hpipm's QP, the delay's
carry-forward, the drives' limiter) with its prediction of the six DOFs as inputs
(``fmu/predicted_motion.py``), and a third component, the file's predictor run on the
file's MRU record at export and replayed, so that the three connect as ``ocp simulate``'s loop.

Plant: the file's plant (``closed_loop.plant`` mismatch) on the vessel's motion per period
(the Hermite data of ``motion/dof_input.py``) and the MRU record of ``ocp simulate``, for
``closed_loop.duration_s``, started at rest as ``ocp simulate`` starts it.
"""
import casadi as ca
import numpy as np

from ...control.loop_engine import loop_engine, run_compiled
from ...fmu.component import Component, Variable
from ...fmu.discrete import controller_functions, plant_functions, read_names, table_functions
from ...fmu.package import hpipm_link
from ...fmu.predicted_motion import PredictedMotionLaw, predicted_inputs
from ...motion.dof_input import DOFS, DofInput, interval_inputs
from .feedforward import SENSORS
from .model import PARAM_NAMES, STATE_NAMES
from .pid import AXES
from .simulate import models, mpc_law, mpc_prediction_columns, record
from .simulate import pid_law as file_pid_law

CONTROLLERS = ("pid", "mpc")
CONTROLS = ("drum_acceleration", "theta_acceleration", "gamma_acceleration")
BIG = {"m": 1e4, "m/s": 1e2, "m/s2": 1e3, "rad": 1e6, "rad/s": 1e3, "rad/s2": 1e4, "N": 1e10, "": 1e12}
_LINEAR = ("surge", "sway", "heave")
UNITS = {"load_x": "m", "load_y": "m", "load_z": "m", "load_vx": "m/s", "load_vy": "m/s", "load_vz": "m/s",
         "D_x": "m", "D_y": "m", "D_z": "m", "drum_angle": "rad", "theta": "rad", "gamma": "rad",
         "drum_speed": "rad/s", "theta_rate": "rad/s", "gamma_rate": "rad/s",
         **{c: "rad/s2" for c in CONTROLS}, "rope_tension": "N", "rope_tension_raw": "N", "rope_speed": "m/s",
         "dynamic_coefficient": "", "goal_integrand": "",
         **{f"measured_{d}": ("m" if d in _LINEAR else "rad") for d in _LINEAR + ("roll", "pitch", "yaw")},
         **{f"measured_{d}_rate": ("m/s" if d in _LINEAR else "rad/s") for d in _LINEAR + ("roll", "pitch", "yaw")},
         **{d: ("m" if d in _LINEAR else "rad") for d in DOFS},
         **{f"{d}_rate": ("m/s" if d in _LINEAR else "rad/s") for d in DOFS}}
DESCRIPTIONS = {"D_x": "jib tip position", "theta": "jib element angle theta", "gamma": "jib element angle gamma",
                "rope_tension": "rope tension (tension only)", "rope_tension_raw": "rope spring-damper force",
                **{f"measured_{d}": f"vessel {d} as the MRU measured it" for d in _LINEAR + ("roll", "pitch", "yaw")},
                **{f"measured_{d}_rate": f"vessel {d} rate as measured" for d in _LINEAR + ("roll", "pitch", "yaw")}}


def _variable(name, start=0.0):
    if name.startswith("predicted_"):
        channel, sample = name[len("predicted_"):].rsplit("_", 1)
        unit = UNITS[channel]
        what = f"vessel {channel.replace('_', ' ')}"
        return Variable(name, unit, f"{what}: predicted, sample {sample} of the prediction made now", float(start),
                        -BIG[unit], BIG[unit])
    unit = UNITS[name]
    return Variable(name, unit, DESCRIPTIONS.get(name, name.replace("_", " ")), float(start), -BIG[unit], BIG[unit])


def _delay(cfg):
    return int(round(cfg.closed_loop.delay_s / cfg.closed_loop.period_s))


def _periods(cfg):
    return int(round(cfg.closed_loop.duration_s / cfg.closed_loop.period_s))


def pid_law(cfg, nominal, par=None):
    """The file's feedforward + PID; ``par``: symbols of (z_kp, horizontal_kp). The loops'
    PIDs are unbounded, so the proportional gain enters only as the factor of the error."""
    law = file_pid_law(cfg, nominal)
    if par is not None:
        for axis, pid in zip(AXES, law.pids):
            pid.kp = par[0] if axis == "z" else par[1]
    return law


def _tunables(cfg):
    g = cfg.closed_loop.pid
    return (Variable("z_kp", "", "vertical loop: proportional gain (closed_loop.pid.z_kp)", g.z_kp, 0.0, 100.0),
            Variable("horizontal_kp", "", "radial and tangential loops: proportional gain", g.horizontal_kp,
                     0.0, 100.0))


def sea_table(cfg):
    """The plant's columns of periods 0 .. n: the vessel's motion inputs, then the MRU's
    values and rates as measured at the period's start."""
    n, rec = _periods(cfg), record(cfg)
    o = rec.offset
    inputs = interval_inputs(rec.values[o:o + n + 2], rec.rates[o:o + n + 2])
    return np.vstack([inputs, rec.measured[0][o:o + n + 1].T, rec.measured[1][o:o + n + 1].T])


def plant_component(cfg, name):
    c = cfg.closed_loop
    _, plant, _, _ = models(cfg)
    table = sea_table(cfg)
    ni = len(DofInput.names)
    x0 = np.asarray(plant.rest.start_state(table[:ni, 0])).ravel()
    extra = [n for n in plant.output_names if n not in STATE_NAMES and n not in CONTROLS]
    ident = f"{name}_plant"
    init, step, ns = plant_functions(ident, plant, c.period_s, c.substeps, STATE_NAMES, len(SENSORS), ni,
                                     plant.param_values[:len(PARAM_NAMES)], x0, extra)
    out_names = [*STATE_NAMES, *SENSORS, *extra]
    _, y0 = init(np.zeros(plant.nu), [], table[:, 0])
    return Component(ident, f"{cfg.name}: the jib crane plant on the file's vessel motion (RK4, {c.substeps} "
                            f"substeps per {c.period_s} s)", c.period_s, tuple(_variable(n) for n in CONTROLS),
                     tuple(_variable(n) for n in out_names), (), init, step, ns, table,
                     notes={"initial_outputs": dict(zip(out_names, np.asarray(y0).ravel())), "x0": x0})


def prediction_law(cfg):
    """The file's MPC (``simulate.mpc_law``) reading its prediction of the six DOFs as inputs."""
    qp = cfg.closed_loop.mpc.qp_solver
    if qp not in (None, "hpipm"):
        raise ValueError(f"closed_loop.mpc.qp_solver: {qp}: the MPC's FMU links hpipm")
    return PredictedMotionLaw(mpc_law(cfg), cfg.closed_loop.period_s, DOFS, tuple(f"{d}_rate" for d in DOFS))


def mpc_component(cfg, name, initial, law=None):
    """The MPC as sqp-rti on hpipm with its prediction as inputs; ``law``: its
    :func:`prediction_law`, if built already."""
    c = cfg.closed_loop
    law = law or prediction_law(cfg)
    names = STATE_NAMES + law.names
    ident = f"{name}_controller"
    init, step, ns = controller_functions(ident, law, names, ca.MX.sym("parameters", 0), c.period_s, _delay(cfg))
    return Component(ident, f"{cfg.name}: the MPC of the jib crane's three drives as sqp-rti on hpipm "
                            f"({law.N} intervals of {c.period_s} s), its prediction as inputs, delay {_delay(cfg)} "
                            "period(s)", c.period_s, tuple(_variable(n, initial.get(n, 0.0)) for n in names),
                     tuple(_variable(n) for n in CONTROLS), (), init, step, ns, None, output_variability="discrete",
                     link=hpipm_link(), notes={"qp_solver": "hpipm", "prediction": law})


def controller_component(cfg, name, controller="pid", initial=None, law=None):
    """The controller FMU's component; ``initial``: the other components' outputs at t = 0
    by name (the inputs' start values); ``law``: the MPC's :func:`prediction_law`."""
    if controller not in CONTROLLERS:
        raise ValueError(f"--controller {controller}: the jib crane's controller FMU holds "
                         f"{', '.join(CONTROLLERS)}")
    initial = initial or {}
    if controller == "mpc":
        return mpc_component(cfg, name, initial, law)
    c = cfg.closed_loop
    _, _, nominal, _ = models(cfg)
    names = read_names(pid_law(cfg, nominal), STATE_NAMES + SENSORS, pid_law(cfg, nominal).n_state, ca.SX)
    tunables = _tunables(cfg)
    par = ca.SX.sym("parameters", len(tunables))
    law = pid_law(cfg, nominal, par)
    ident = f"{name}_controller"
    init, step, ns = controller_functions(ident, law, names, par, c.period_s, _delay(cfg))
    return Component(ident, f"{cfg.name}: IK feedforward + PID of the jib crane's three drives, delay "
                            f"{_delay(cfg)} period(s) of {c.period_s} s", c.period_s,
                     tuple(_variable(n, initial.get(n, 0.0)) for n in names), tuple(_variable(n) for n in CONTROLS),
                     tunables, init, step, ns, None, output_variability="discrete")


def predictions(cfg, periods, law=None):
    """The MPC FMU's prediction inputs per sample (by name, arrays over the samples): what the
    file's predictor gives at each sample j from the MRU record, ``predict(j, delay + N)``."""
    from ...control.prediction import predictor_from_config
    c, rec = cfg.closed_loop, record(cfg)
    predictor = predictor_from_config(c.mpc, c.period_s, (rec.values, rec.rates), rec.measured, rec.offset)
    return predicted_inputs(predictor, law or prediction_law(cfg), periods)


def predictor_component(cfg, name, law=None):
    """The file's predictor run on the file's MRU record at export, replayed: at t_k the
    prediction made at sample k (the MPC's FMU's prediction inputs)."""
    c = cfg.closed_loop
    table = predictions(cfg, _periods(cfg) + 1, law)
    names = list(table)
    init, step, ns = table_functions(f"{name}_predictor", len(names))
    return Component(f"{name}_predictor", f"{cfg.name}: the {c.mpc.predictor} predictor's output on the file's "
                                          "MRU record, computed at export and replayed", c.period_s, (),
                     tuple(_variable(n) for n in names), (), init, step, ns, np.vstack([table[n] for n in names]),
                     notes={"initial_outputs": {n: float(table[n][0]) for n in names}})


def components(cfg, name, controller="pid"):
    """{instance name: Component} of the file: controller, plant and, for the MPC, the
    replay of its predictor."""
    if controller not in CONTROLLERS:
        raise ValueError(f"--controller {controller}: the jib crane's controller FMU holds "
                         f"{', '.join(CONTROLLERS)}")
    parts, law = {"plant": plant_component(cfg, name)}, None
    if controller == "mpc":
        law = prediction_law(cfg)
        parts["predictor"] = predictor_component(cfg, name, law)
    initial = {k: v for c in parts.values() for k, v in c.notes["initial_outputs"].items()}
    return {"controller": controller_component(cfg, name, controller, initial, law), **parts}


def reference_run(cfg, periods, controller="pid"):
    """The loop engine's run of the file's controller and plant over ``periods`` (compiled,
    as ``ocp operability`` runs it): (engine, Y, U, X, measured sensor channels)."""
    c = cfg.closed_loop
    _, plant, nominal, _ = models(cfg)
    law = pid_law(cfg, nominal) if controller == "pid" else mpc_law(cfg)
    engine = loop_engine(plant, law, c.period_s, c.substeps, STATE_NAMES, len(DofInput.names), SENSORS, _delay(cfg))
    columns = sea_table(cfg)[:, :periods]
    ni = len(DofInput.names)
    sensors = columns[ni:]
    if controller == "mpc":
        columns = np.vstack([columns, mpc_prediction_columns(cfg, record(cfg), law)[:, :periods]])
    x0 = np.asarray(plant.rest.start_state(columns[:ni, 0])).ravel()
    fixed = plant.param_values[:len(PARAM_NAMES)]
    acc0 = engine.initial_acc(x0, law.initial_state(), fixed, columns[:, 0])
    (_, out), = run_compiled(engine, acc0, fixed, [columns])
    Y, U, _, X = engine.split(out)
    return engine, Y, U, X, sensors
