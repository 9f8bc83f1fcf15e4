"""The loop engine stepped from Python around a controller in Python
(``control/stepped_loop.py``), on the A-frame: a Python controller that evaluates the PID
law gives the compiled law's run to the last bit, sees the measurement ``delay`` periods
old, and a run that diverges stops naming the time."""
import casadi as ca
import numpy as np
import pytest
from conftest import problem_data

from offshore_ocp.control.loop_engine import run_compiled
from offshore_ocp.control.stepped_loop import run_controller
from offshore_ocp.devices.aframe.loop import SENSORS, MruRecord, engine_for, mru_columns, plant_model
from offshore_ocp.devices.aframe.simulate import pid_controller, scenario
from offshore_ocp.io.config import parse_config

N = 200


@pytest.fixture(scope="module")
def case():
    data = problem_data("aframe_mpc.yaml", **{"closed_loop.duration_s": 30.0, "closed_loop.delay_s": 0.3})
    cfg = parse_config(data)
    sc = scenario(cfg)
    plant = plant_model(sc)
    inputs, sensors = mru_columns(sc, MruRecord.of(sc))
    fixed = np.asarray(plant.param_values, float)[:len(plant.p) - inputs.shape[0]]
    return cfg, sc, plant, np.vstack([inputs, sensors]), fixed


class LawInPython:
    """The PID law evaluated on numbers once per period, its memory kept here."""

    def __init__(self, law, names, period):
        t, m, c = ca.SX.sym("t"), ca.SX.sym("m", len(names)), ca.SX.sym("c", law.n_state)
        u, c_next, _ = law.step(t, dict(zip(names, ca.vertsplit(m))), c)
        self.F = ca.Function("law", [t, m, c], [u, c_next])
        self.names, self.period = names, period
        self.t, self.c, self.seen = 0.0, law.initial_state(), []

    def __call__(self, k, measured):
        self.seen.append(measured)
        u, self.c = self.F(self.t, [measured[n] for n in self.names], self.c)
        self.t += self.period                  # as the engine's clock: a sum of periods
        return np.asarray(u).ravel()


def test_a_python_controller_gives_the_compiled_laws_run(case):
    cfg, sc, plant, columns, fixed = case
    law = pid_controller(cfg, sc)
    compiled_engine = engine_for(sc, plant, law)
    acc0 = compiled_engine.initial_acc(plant.x0, law.initial_state(), fixed, columns[:, 0])
    ((acc_c, out_c),) = run_compiled(compiled_engine, acc0, fixed, [columns[:, :N]])
    stepped = engine_for(sc, plant)
    controller = LawInPython(law, stepped.names, sc.period_s)
    acc_s, out_s, wall = run_controller(stepped, plant.x0, fixed, columns[:, :N], controller)
    Yc, Uc, _, Xc = compiled_engine.split(out_c)
    Ys, Us, _, Xs = stepped.split(out_s)
    assert np.array_equal(Uc, Us) and np.array_equal(Xc, Xs) and np.array_equal(Yc, Ys)
    assert np.array_equal(compiled_engine.x_end(acc_c), stepped.x_end(acc_s)) and wall > 0
    # the controller saw the plant's states and the MRU's channels of period k - 3
    d = sc.delay_periods
    assert d == 3
    names = list(stepped.names)
    for k in (0, 2, 3, 57, N - 1):
        seen = controller.seen[k]
        j = max(k - d, 0)
        assert seen["load_z"] == Xs[names.index("load_z"), j]
        assert seen["pulley_vz"] == columns[stepped.n_plant_inputs + SENSORS.index("pulley_vz"), j]


def test_a_diverging_run_stops_naming_the_time(case):
    _, sc, plant, columns, fixed = case
    engine = engine_for(sc, plant)
    with pytest.raises(FloatingPointError, match=r"closed loop \(kick\) diverged at t = 0.6 s"):
        run_controller(engine, plant.x0, fixed, columns[:, :N], lambda k, m: [np.nan if k == 5 else 0.0],
                       label="kick")
    with pytest.raises(ValueError, match="returned 2 inputs, the model takes 1"):
        run_controller(engine, plant.x0, fixed, columns[:, :N], lambda k, m: [0.0, 0.0])
