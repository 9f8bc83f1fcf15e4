"""The jib crane's OCP in an irregular sea with the deck's six DOFs sampled per interval
(motion/sampled_dofs.py) against the same OCP with the sea's sines carried symbolically."""
import casadi as ca
import numpy as np
import pytest
from conftest import problem_data

from offshore_ocp.devices.jib_crane.problem import build, solve
from offshore_ocp.io.config import parse_config
from offshore_ocp.motion.dof_input import DOFS
from offshore_ocp.motion.irregular import dof_kinematics
from offshore_ocp.motion.sampled_dofs import SampledDofMotion, sampled_dof_values
from offshore_ocp.motion.vessel import vessel_motion


def sea_problem(horizon_s, interval_s, **limits):
    data = problem_data("jib_crane_aux.yaml", horizon_s=horizon_s, interval_s=interval_s)
    data["vessel"] = {"sea_state": {"hs": 2.5, "tp": 9.0, "seed": 1}}
    data["limits"].update(limits)
    return parse_config(data)


def hermite_bounds(motion, h):
    """h^4 max|q''''| / 384 of each DOF's cubic Hermite curve, with max|q''''| <= sum |a| w^4
    of its series."""
    return np.array([h**4 * sum(abs(a) * w**4 for a, w in zip(s.amplitudes, s.omegas)) / 384
                     for s in (getattr(motion, dof) for dof in DOFS)])


def curve_on(sea, times, values):
    """The sampled DOFs and their rates (6 x len(times)), each time with its interval's values."""
    t = ca.SX.sym("t")
    q = ca.vertcat(*sea.dof(t))
    f = ca.Function("curve", [t, sea.symbols], [q, ca.jacobian(q, t)]).map(len(times))
    return (np.asarray(v) for v in f(np.reshape(times, (1, -1)), values))


def test_the_sampled_dofs_are_the_motion_at_the_nodes_and_within_the_hermite_bound_inside():
    cfg = sea_problem(6.0, 0.1)
    motion, h = vessel_motion(cfg), cfg.interval_s
    grid = np.linspace(0.0, cfg.horizon_s, cfg.intervals + 1)
    values = sampled_dof_values(motion, grid)
    assert values.shape == (25, cfg.intervals)
    np.testing.assert_array_equal(values[0], grid[:-1])
    sea = SampledDofMotion(h)
    q, rate, _ = dof_kinematics(motion, grid)
    scale = np.abs(q).max(axis=1, keepdims=True)
    for ends, times in ((slice(None, -1), grid[:-1]), (slice(1, None), grid[1:])):
        q_s, rate_s = curve_on(sea, times, values)
        assert np.all(np.abs(q_s - q[:, ends]) <= 1e-12 * scale)
        assert np.all(np.abs(rate_s - rate[:, ends]) <= 1e-12 * np.abs(rate).max(axis=1, keepdims=True))
    middle = grid[:-1] + h / 2              # where tau^2 (h - tau)^2 / 24, the curve's error, peaks
    q_s, _ = curve_on(sea, middle, values)
    error = np.abs(q_s - dof_kinematics(motion, middle)[0]).max(axis=1)
    assert np.all(error <= hermite_bounds(motion, h) + 1e-12 * scale.ravel())


def test_the_idle_load_follows_the_symbolic_one_within_the_hermite_error():
    """The drives idle over 10 s. The rope's end D moves with the deck: its error is at most
    |dp| + |r'_D| sum |d angle| (each elementary rotation moves a point by at most its angle
    times the point's distance), |r'_D| <= |pedestal| + d + L_D. The load is driven by D
    through the rope: the error's slow part (its mean over an interval, in the sea's band,
    far below the rope-load axial mode at ~18 rad/s, the pendulum overdamped by the drag)
    passes with a gain near 1, its fast part (harmonics of 2 pi / h, above the axial mode)
    with a gain below 1; each part is at most the bound, so twice the bound holds both."""
    cfg = sea_problem(10.0, 0.1)
    symbolic, sampled = (build(cfg, "ipopt", sampled=s) for s in (False, True))
    exact, fed = symbolic.simulate(), sampled.simulate()
    np.testing.assert_allclose(fed.t, exact.t, rtol=0, atol=1e-12)
    params = sampled.setup.parameters
    reach = np.linalg.norm(params.pedestal) + params.jib_length + params.element_length
    e = hermite_bounds(sampled.setup.motion, sampled.interval_length)
    rope_end = e[:3].sum() + reach * e[3:].sum()

    def gap(kind):
        return np.linalg.norm([fed.y[f"{kind}_{a}"] - exact.y[f"{kind}_{a}"] for a in "xyz"], axis=0).max()

    assert gap("D") <= rope_end
    assert gap("load") <= 2 * rope_end
    assert np.abs(exact.y["load_z"] - exact.y["load_z"][0]).max() > 1e4 * rope_end     # the sea moves it
    assert fed.objective == pytest.approx(exact.objective, rel=1e-6)


@pytest.mark.slow
def test_ipopt_reaches_the_symbolic_objective():
    """IPOPT from the IK start on 1 s, drives starting at rest (their spin-up costs goal):
    the same objective to 1e-6 relative (the curve's error is ~1e-8 of the motion at
    h = 0.05 s), both converged."""
    cfg = sea_problem(1.0, 0.05, drives_start_at_rest=True)
    symbolic, sampled = (solve(cfg, build(cfg, "ipopt", sampled=s), "ipopt", {}) for s in (False, True))
    assert symbolic.success and sampled.success
    assert sampled.objective > 0
    assert sampled.objective == pytest.approx(symbolic.objective, rel=1e-6)
