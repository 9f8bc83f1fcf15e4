"""max_violation(ocp, result): the largest excess of any bound on the result's integration
grid, each excess divided by its bound's scale.

A cart (pos'' = F) with a state bound, a control bound, an output bound (drive power F vel)
and a path bound that depends on time and on a parameter. Results are built by hand with a
known excess on one sample (first, middle or last grid point), so the expected value is
(excess) / scale in closed form; a feasible result gives exactly 0. A solved problem with
an active control bound gives ipopt's residual, and a known shift of its control is found.
"""
import casadi as ca
import numpy as np
import pytest

from offshore_ocp import Model, Ocp
from offshore_ocp.ocp.multiple_shooting import max_violation
from offshore_ocp.ocp.result import Result

T, INTERVALS, STEPS = 2.0, 4, 2
SAMPLES = INTERVALS * STEPS + 1
DRIFT = 0.25                       # parameter: the creep rate in pos - drift t <= 2
VEL_MAX, F_MIN, F_MAX, POWER_MAX, CREEP_MAX, CREEP_SCALE = 1.0, -2.0, 3.0, 1.5, 2.0, 4.0


def cart_ocp():
    """Bounds: |vel| <= 1 (scale 1), -2 <= F <= 3 (scale 3), |F vel| <= 1.5 (scale 1.5),
    pos - drift t <= 2 with the scale given explicitly (4)."""
    pos, vel, F = ca.SX.sym("pos"), ca.SX.sym("vel"), ca.SX.sym("F")
    drift, t = ca.SX.sym("drift"), ca.SX.sym("t")
    model = Model.from_casadi(ca.vertcat(pos, vel), F, ca.vertcat(vel, F), p=drift, t=t,
                              param_values=[DRIFT], outputs={"power": F * vel})
    ocp = Ocp(model, horizon=T, intervals=INTERVALS, steps_per_interval=STEPS)
    ocp.bound(vel, -VEL_MAX, VEL_MAX)
    ocp.bound(F, F_MIN, F_MAX)
    ocp.bound(ocp.y["power"], -POWER_MAX, POWER_MAX)
    ocp.bound(pos - drift * t, None, CREEP_MAX, name="creep", scale=CREEP_SCALE)
    return ocp


def feasible_result():
    """Every bound strictly inactive at every sample."""
    t = np.linspace(0.0, T, SAMPLES)
    x = {"pos": np.full(SAMPLES, 1.0), "vel": np.full(SAMPLES, 0.2)}
    u = {"F": np.full(SAMPLES, 0.5)}
    return Result(0.0, t, x, u, {}, np.zeros(0))


def with_sample(result, sample, **values):
    """A copy of ``result`` with states / controls replaced at one grid sample."""
    x = {k: v.copy() for k, v in result.x.items()}
    u = {k: v.copy() for k, v in result.u.items()}
    for name, value in values.items():
        (x if name in x else u)[name][sample] = value
    return Result(0.0, result.t, x, u, {}, np.zeros(0))


LAST, MIDDLE = SAMPLES - 1, SAMPLES // 2
# (sample, replaced values, expected scaled excess); each case breaks exactly one bound
CASES = {
    "state_upper_first": (0, {"vel": 1.25}, (1.25 - VEL_MAX) / 1.0),
    "state_lower_last": (LAST, {"vel": -1.5}, (-VEL_MAX + 1.5) / 1.0),
    "control_lower_middle": (MIDDLE, {"F": -2.6}, (F_MIN + 2.6) / 3.0),
    "control_upper_last": (LAST, {"F": 3.9}, (3.9 - F_MAX) / 3.0),
    "output_upper": (3, {"vel": 0.8, "F": 2.5}, (0.8 * 2.5 - POWER_MAX) / POWER_MAX),
    "output_lower": (5, {"vel": -0.9, "F": 2.0}, (-POWER_MAX + 0.9 * 2.0) / POWER_MAX),
    # at t = T the allowed pos is 2 + drift T = 2.5: a wrong t or drift gives 0.2 instead
    "path_time_and_parameter_last": (LAST, {"pos": 2.8}, (2.8 - DRIFT * T - CREEP_MAX) / CREEP_SCALE),
}


def test_feasible_result_has_no_violation():
    assert max_violation(cart_ocp(), feasible_result()) == 0.0


@pytest.mark.parametrize("case", CASES)
def test_known_violation_of_one_bound(case):
    sample, values, expected = CASES[case]
    assert expected > 0.05
    got = max_violation(cart_ocp(), with_sample(feasible_result(), sample, **values))
    assert got == pytest.approx(expected, rel=1e-12)


def test_several_violations_give_the_largest():
    result = feasible_result()
    for sample, values, _ in CASES.values():
        if sample != LAST:                       # one case per sample, none overwritten
            result = with_sample(result, sample, **values)
    expected = max(e for s, _, e in CASES.values() if s != LAST)
    assert max_violation(cart_ocp(), result) == pytest.approx(expected, rel=1e-12)


def test_solved_result_and_a_known_shift_of_its_control():
    """x' = u, x(0) = 1, min int x^2 + u^2 with u >= -0.5 (active at the start, u*(0) = -0.96
    unconstrained): the solve's own figure is ipopt's bound residual (tol 1e-8 over the
    scale 0.5); lowering u by 0.1 everywhere exceeds the bound by 0.1 minus the margin of
    the lowest sample."""
    x, u = ca.SX.sym("x"), ca.SX.sym("u")
    ocp = Ocp(Model.from_casadi(x, u, u), horizon=T, intervals=20)
    ocp.minimize_integral(x ** 2 + u ** 2)
    ocp.initial_state([1.0])
    ocp.bound(u, -0.5, None)
    res = ocp.solve(method="ipopt")
    assert res.stats["success"]
    assert res.stats["max_violation"] == max_violation(ocp, res) < 1e-7
    assert np.isclose(res.u["u"].min(), -0.5, atol=1e-6)             # the bound is active
    shifted = Result(res.objective, res.t, res.x, {"u": res.u["u"] - 0.1}, res.y, res.theta)
    expected = (-0.5 - (res.u["u"].min() - 0.1)) / 0.5
    assert max_violation(ocp, shifted) == pytest.approx(expected, rel=1e-12)
    assert expected == pytest.approx(0.2, abs=1e-5)
