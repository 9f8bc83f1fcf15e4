"""The pulley's path and the vessel's six DOFs given as numbers per interval are one Hermite
curve and one layout of inputs: the A-frame's and the jib crane's forms agree exactly, and
both devices' sampled problems hold their parameters the same way."""
import casadi as ca
import numpy as np
import pytest
from conftest import problem_data

from offshore_ocp.devices.aframe.problem import build as build_aframe
from offshore_ocp.devices.jib_crane.problem import build as build_jib_crane
from offshore_ocp.io.config import parse_config
from offshore_ocp.motion import dof_input, pulley_input
from offshore_ocp.motion.sampled_dofs import sampled_dof_values
from offshore_ocp.motion.sampled_pulley import sampled_values
from offshore_ocp.motion.vessel import vessel_motion

rng = np.random.default_rng(7)


def test_the_pulley_and_the_dofs_are_one_curve():
    """The same ends in the pulley's three coordinates and the first three DOFs: the same
    values inside, to the last bit."""
    h = 0.1
    pulley, dofs = pulley_input.PulleyInput((0.0, 0.0, 0.0), h), dof_input.DofInput(h)
    t = ca.SX.sym("t")
    along_pulley = ca.Function("p", [t, pulley.symbols], [pulley.pulley(t)])
    along_dofs = ca.Function("d", [t, dofs.symbols], [ca.vertcat(*dofs.dof(t))])
    r, v = rng.standard_normal((2, 2, 3))
    q, q_rate = np.zeros((2, 6)), np.zeros((2, 6))
    q[:, :3], q_rate[:, :3] = r, v
    for tau in (0.0, 0.037, h):
        a = np.asarray(along_pulley(tau, pulley_input.interval_inputs(r, v)[:, 0])).ravel()
        b = np.asarray(along_dofs(tau, dof_input.interval_inputs(q, q_rate)[:, 0])).ravel()
        assert np.array_equal(a, b[:3])


def test_one_layout_of_the_inputs():
    """(q_0, q'_0, q_1, q'_1) per interval, each block the motion's width."""
    q, rate = rng.standard_normal((2, 5, 6))
    six = dof_input.interval_inputs(q, rate)
    three = pulley_input.interval_inputs(q[:, :3], rate[:, :3])
    assert np.array_equal(six.reshape(4, 6, 4)[:, :3, :].reshape(12, 4), three)
    assert np.array_equal(dof_input.interval_inputs(q.T, rate.T), six)
    with pytest.raises(ValueError, match=r"\(N \+ 1\) x 3"):
        pulley_input.interval_inputs(q, rate)


def sea_config(name, horizon_s):
    data = problem_data(name, horizon_s=horizon_s)
    data["vessel"] = {"sea_state": {"hs": 2.5, "tp": 9.0, "seed": 1}}
    return parse_config(data)


def test_both_devices_hold_a_sampled_sea_the_same_way():
    """The physical parameters in every interval, the sampled motion below them, each
    interval's start time first."""
    cfg = sea_config("aframe_heave.yaml", 2.0)
    ocp = build_aframe(cfg, "ipopt", sampled=True)
    sampled = sampled_values(vessel_motion(cfg), ocp.setup.parameters.pulley, ocp.grid)
    cfg_j = sea_config("jib_crane_aux.yaml", 2.0)
    ocp_j = build_jib_crane(cfg_j, "ipopt", sampled=True)
    sampled_j = sampled_dof_values(vessel_motion(cfg_j), ocp_j.grid)
    for o, s in ((ocp, sampled), (ocp_j, sampled_j)):
        P, n = o.parameter_matrix(), len(o.p) - s.shape[0]
        assert np.array_equal(P[n:], s) and np.array_equal(s[0], o.grid[:-1])
        assert np.array_equal(P[:n], np.repeat(o.param_values[:n, None], o.intervals, axis=1))
