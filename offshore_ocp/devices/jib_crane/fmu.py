"""``ocp export-fmu`` for the jib crane: the feedforward + PID and the plant of ``ocp simulate``
as FMU components (``fmu/discrete.py``).

Controller (``pid``): ``pid.py``'s law (the quasi-static IK's feedforward,
the three loop PIDs, the servo law and the drives' limiter) with its delay; inputs the
plant's states it reads and the MRU's six DOFs and their rates as measured; outputs the
three drives' accelerations; parameters the loops' proportional gains (``z_kp``,
``horizontal_kp``). The integral and derivative gains stay as the file has them (whether a
loop has those terms is the law's structure).

Plant: the file's plant (``closed_loop.plant`` mismatch) on the vessel's motion per period
(the Hermite data of ``motion/dof_input.py``) and the MRU record of ``ocp simulate``, for
``closed_loop.duration_s``, started at rest as ``ocp simulate`` starts it.
"""
import numpy as np

from ...control.loop_engine import loop_engine, run_compiled
from ...fmu.component import Component, Variable
from ...fmu.discrete import controller_functions, plant_functions, read_names
from ...motion.dof_input import DofInput, interval_inputs
from .feedforward import SENSORS
from .model import PARAM_NAMES, STATE_NAMES
from .pid import AXES
from .simulate import models, record
from .simulate import pid_law as file_pid_law

CONTROLLERS = ("pid",)
CONTROLS = ("drum_acceleration", "theta_acceleration", "gamma_acceleration")
BIG = {"m": 1e4, "m/s": 1e2, "m/s2": 1e3, "rad": 1e6, "rad/s": 1e3, "rad/s2": 1e4, "N": 1e10, "": 1e12}
_LINEAR = ("surge", "sway", "heave")
UNITS = {"load_x": "m", "load_y": "m", "load_z": "m", "load_vx": "m/s", "load_vy": "m/s", "load_vz": "m/s",
         "D_x": "m", "D_y": "m", "D_z": "m", "drum_angle": "rad", "theta": "rad", "gamma": "rad",
         "drum_speed": "rad/s", "theta_rate": "rad/s", "gamma_rate": "rad/s",
         **{c: "rad/s2" for c in CONTROLS}, "rope_tension": "N", "rope_tension_raw": "N", "rope_speed": "m/s",
         "dynamic_coefficient": "", "goal_integrand": "",
         **{f"measured_{d}": ("m" if d in _LINEAR else "rad") for d in _LINEAR + ("roll", "pitch", "yaw")},
         **{f"measured_{d}_rate": ("m/s" if d in _LINEAR else "rad/s") for d in _LINEAR + ("roll", "pitch", "yaw")}}
DESCRIPTIONS = {"D_x": "jib tip position", "theta": "jib element angle theta", "gamma": "jib element angle gamma",
                "rope_tension": "rope tension (tension only)", "rope_tension_raw": "rope spring-damper force",
                **{f"measured_{d}": f"vessel {d} as the MRU measured it" for d in _LINEAR + ("roll", "pitch", "yaw")},
                **{f"measured_{d}_rate": f"vessel {d} rate as measured" for d in _LINEAR + ("roll", "pitch", "yaw")}}


def _variable(name, start=0.0):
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


def controller_component(cfg, name, controller="pid", initial=None):
    if controller not in CONTROLLERS:
        raise ValueError(f"--controller {controller}: the jib crane's controller FMU holds "
                         f"{', '.join(CONTROLLERS)} (its MPC's motion inputs are the six DOFs: not exported yet)")
    import casadi as ca
    c = cfg.closed_loop
    _, _, nominal, _ = models(cfg)
    names = read_names(pid_law(cfg, nominal), STATE_NAMES + SENSORS, pid_law(cfg, nominal).n_state, ca.SX)
    tunables = _tunables(cfg)
    par = ca.SX.sym("parameters", len(tunables))
    law = pid_law(cfg, nominal, par)
    ident = f"{name}_controller"
    init, step, ns = controller_functions(ident, law, names, par, c.period_s, _delay(cfg))
    initial = initial or {}
    return Component(ident, f"{cfg.name}: IK feedforward + PID of the jib crane's three drives, delay "
                            f"{_delay(cfg)} period(s) of {c.period_s} s", c.period_s,
                     tuple(_variable(n, initial.get(n, 0.0)) for n in names), tuple(_variable(n) for n in CONTROLS),
                     tunables, init, step, ns, None, output_variability="discrete")


def components(cfg, name, controller="pid"):
    """{instance name: Component} of the file: controller and plant."""
    plant = plant_component(cfg, name)
    return {"controller": controller_component(cfg, name, controller, plant.notes["initial_outputs"]), "plant": plant}


def reference_run(cfg, periods):
    """The loop engine's run of the file's PID and plant over ``periods`` (compiled, as
    ``ocp operability`` runs it): (engine, Y, U, X, measured sensor channels)."""
    c = cfg.closed_loop
    _, plant, nominal, _ = models(cfg)
    law = pid_law(cfg, nominal)
    engine = loop_engine(plant, law, c.period_s, c.substeps, STATE_NAMES, len(DofInput.names), SENSORS, _delay(cfg))
    columns = sea_table(cfg)[:, :periods]
    ni = len(DofInput.names)
    x0 = np.asarray(plant.rest.start_state(columns[:ni, 0])).ravel()
    fixed = plant.param_values[:len(PARAM_NAMES)]
    acc0 = engine.initial_acc(x0, law.initial_state(), fixed, columns[:, 0])
    (_, out), = run_compiled(engine, acc0, fixed, [columns])
    Y, U, _, X = engine.split(out)
    return engine, Y, U, X, columns[ni:]
