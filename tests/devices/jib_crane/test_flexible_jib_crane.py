"""The full (flexible-jib) model of the jib crane, section 10.3.2: the stiff limit is the
simplified model, the jib's statics is beam theory, the base reactions (10.46) balance
weight and momentum, energy is conserved without damping, and the drive springs hold the
optimised drives within 0.1 %."""
import dataclasses

import numpy as np
import pytest
from conftest import PROBLEMS

from offshore_ocp import load_problem
from offshore_ocp.devices.jib_crane.full_model import FlexibleJibCrane
from offshore_ocp.devices.jib_crane.full_model_parameters import DRIVE_NAMES, DriveSpring, FlexibleJibParameters
from offshore_ocp.devices.jib_crane.model import JibCraneParameters
from offshore_ocp.devices.jib_crane.replay import (
    drive_functions_from_result,
    drive_functions_from_table,
    plot_verify,
    verify,
)
from offshore_ocp.motion import VesselMotion
from offshore_ocp.rfem.modal_beam import CantileverModes
from offshore_ocp.rfem.section import Material

PROBLEM = PROBLEMS / "jib_crane_aux.yaml"
AT_REST = VesselMotion()


@pytest.fixture(scope="module")
def problem():
    return load_problem(PROBLEM)


@pytest.fixture(scope="module")
def optimised(problem):
    result = problem.solve("ipopt", threads=2)
    assert result.success and result.objective < 1e-6
    return result


@pytest.fixture(scope="module")
def reference_run(problem, optimised):
    crane = FlexibleJibCrane(problem.setup.parameters, FlexibleJibParameters(), problem.setup.motion)
    return crane, crane.simulate(drive_functions_from_result(optimised), problem.horizon)


def deviation(t, x, y, z, t_ref, ref):
    """|(r - r(0)) - (r_ref - r_ref(0))| over t (the reference interpolated)."""
    e = [np.interp(t, t_ref, ref[k] - ref[k][0]) - (v - v[0])
         for k, v in (("load_x", x), ("load_y", y), ("load_z", z))]
    return np.linalg.norm(np.column_stack(e), axis=1)


def test_coordinates_and_cantilever_modes():
    crane = FlexibleJibCrane(JibCraneParameters(), FlexibleJibParameters(modes=4), AT_REST)
    assert crane.n + 6 == 14 + 4                          # Table 10.1: 14 + m
    assert crane.mass_matrix().shape == (crane.n, crane.n)
    modes = CantileverModes.compute(3, 14.0)
    np.testing.assert_allclose(modes.beta_L, [1.8751041, 4.6940911, 7.8547574], rtol=1e-7)
    EI, mu = 4.4649e8, 293.4
    w = modes.frequencies(EI, mu)
    np.testing.assert_allclose(w, modes.beta_L**2 * np.sqrt(EI / (mu * 14.0**4)), rtol=1e-9)
    off = modes.int_phi_phi - np.diag(np.diag(modes.int_phi_phi))
    assert np.abs(off).max() < 1e-9 * modes.int_phi_phi.max()     # orthogonal modes
    np.testing.assert_allclose(crane.jib_frequencies[:2], [22.13, 138.7], rtol=1e-3)


@pytest.mark.slow
def test_stiff_jib_and_drives_converge_to_the_simplified_model(problem, optimised, reference_run):
    """(a) Jib E and all drive springs x 1, 10, 100: the load's path on the optimised drives
    approaches the simplified model's, the difference ~ 1/stiffness."""
    P, motion = problem.setup.parameters, problem.setup.motion
    drives = drive_functions_from_result(optimised)
    rms = []
    for factor in (1.0, 10.0, 100.0):
        if factor == 1.0:
            out = reference_run[1]
        else:
            crane = FlexibleJibCrane(P, FlexibleJibParameters().stiffened(factor), motion)
            out = crane.simulate(drives, problem.horizon)
        d = deviation(out["t"], out["load_x"], out["load_y"], out["load_z"], optimised.t, optimised.y)
        rms.append(np.sqrt(np.mean(d**2)))
    assert rms[0] > 1e-3                        # the flexible jib matters at 1x (~6 mm) ...
    assert rms[1] < rms[0] / 5 and rms[2] < rms[1] / 5
    assert rms[2] < 1e-4                        # ... and is gone at 100x


@pytest.mark.parametrize("modes, within", [(4, True), (2, False)])
def test_static_tip_deflection_is_beam_theory(modes, within):
    """(b) Cantilever at psi under the hanging element + load at its tip and its own weight:
    transverse deflection P cos(psi) L^3 / 3EI + mu g cos(psi) L^4 / 8EI, within 2 % for
    m = 4 (two modes per plane: 0.4 %); one mode per plane (m = 2) is 2.4 % short."""
    P = JibCraneParameters()
    fp = FlexibleJibParameters(modes=modes)
    crane = FlexibleJibCrane(P, fp, AT_REST)
    L, EI, c = P.jib_length, crane.EI_luffing_plane, np.cos(P.luffing_angle)
    tip_load = (fp.element_mass + P.load_mass) * P.gravity
    theory = tip_load * c * L**3 / (3 * EI) + crane.mass_per_length * P.gravity * c * L**4 / (8 * EI)
    q = crane.q_static[crane.i_modes]
    transverse, lateral = -q[:modes // 2].sum(), q[modes // 2:].sum()   # sagging is along -e3
    error = abs(transverse - theory) / theory
    assert (error < 0.02) == within
    assert 0.005 > error if within else error < 0.04
    assert abs(lateral) < 1e-9 * theory
    assert crane.static_outputs["rope_tension"] == pytest.approx(P.load_mass * P.gravity, rel=1e-9)
    assert crane.static_outputs["load_z"] == pytest.approx(P.load_depth, abs=1e-9)


def test_reactions_at_rest_are_the_weight_and_its_moment():
    """(c) R^(A) with the deck at rest: F = (0, 0, total weight), M = sum m_i g (y_i, -x_i, 0)
    about the deck origin, with the deflected positions from beam theory; also the luffing
    drive holds the weights' moment about the jib foot."""
    P = JibCraneParameters()
    ped = np.array([0.5, -0.3, 0.5])
    fp = FlexibleJibParameters(pedestal_mass=2.0e4, pedestal_com=tuple(ped))
    crane = FlexibleJibCrane(P, fp, AT_REST)
    g, L, psi, EI, mu = P.gravity, P.jib_length, P.luffing_angle, crane.EI_luffing_plane, crane.mass_per_length
    tip_load = (fp.element_mass + P.load_mass) * g
    q_line = mu * g * np.cos(psi)
    tip = (tip_load * np.cos(psi) * L**3 / (3 * EI) + q_line * L**4 / (8 * EI))
    area = (tip_load * np.cos(psi) * L**4 / (8 * EI) + q_line * L**5 / (20 * EI))   # int w ds
    foot = np.array(P.pedestal)
    x_jib = foot[0] + L / 2 * np.cos(psi) + np.sin(psi) * area / L     # sag is along -e3 = (sin, 0, -cos)
    x_tip = foot[0] + L * np.cos(psi) + np.sin(psi) * tip               # G, the plumb element, the load
    first_x = crane.jib_mass * x_jib + (fp.element_mass + P.load_mass) * x_tip + fp.pedestal_mass * ped[0]
    first_y = fp.pedestal_mass * ped[1]
    s = crane.static_outputs
    W = crane.total_mass * g
    assert s["F_z"] == pytest.approx(W, rel=1e-12)
    assert abs(s["F_x"]) < 1e-9 * W and abs(s["F_y"]) < 1e-9 * W and abs(s["M_z"]) < 1e-9 * W
    assert s["M_y"] == pytest.approx(-g * first_x, rel=2e-4)
    assert s["M_x"] == pytest.approx(g * first_y, rel=1e-9)
    moment_at_foot = g * (crane.jib_mass * (x_jib - foot[0]) + (fp.element_mass + P.load_mass) * (x_tip - foot[0]))
    assert crane.preload[1] == pytest.approx(moment_at_foot, rel=2e-4)     # the luffing drive


def test_reactions_in_motion_balance_momentum(problem):
    """R^(A) from the base rows of (10.47) with the deck moving (10.57): dP/dt = F + W + drag
    and dH/dt = M + p_D x F + M_W + r_L x drag, P and H of the whole crane and load."""
    P, motion = problem.setup.parameters, problem.setup.motion
    fp = FlexibleJibParameters(pedestal_mass=2.0e4, pedestal_com=(0.5, -0.3, 0.5))
    crane = FlexibleJibCrane(P, fp, motion)
    out = crane.simulate(None, 5.0, record_every=1)
    t = out["t"]
    h = t[1] - t[0]
    vec = lambda k: np.column_stack([out[f"{k}_{c}"] for c in "xyz"])
    rate = lambda X: (X[2:] - X[:-2]) / (2 * h)
    inner = slice(1, -1)
    F = np.column_stack([out[k] for k in ("F_x", "F_y", "F_z")])[inner]
    M = np.column_stack([out[k] for k in ("M_x", "M_y", "M_z")])[inner]
    drag = np.column_stack([-P.drag * out["load_vx"], -P.drag * out["load_vy"], 0 * t])[inner]
    r_L = np.column_stack([out["load_x"], out["load_y"], out["load_z"]])[inner]
    W = crane.total_mass * P.gravity
    force = rate(vec("momentum")) - (F - [0, 0, W] + drag)
    moment = rate(vec("angular_momentum")) - (M + vec("reaction_transfer")[inner] + vec("weight_moment")[inner]
                                              + np.cross(r_L, drag))
    late = t[inner] > 0.2                      # after the start's fast transient (differencing)
    assert np.abs(F - [0, 0, W]).max() > 0.05 * W          # the deck's motion is felt ...
    assert np.abs(force[late]).max() < 1e-4 * W            # ... and balanced
    assert np.abs(moment[late]).max() < 1e-4 * np.abs(M).max()


@pytest.mark.slow
def test_energy_is_conserved_without_damping():
    """(d) Deck at rest, no damping anywhere (rope, jib, drives, drag), drives held: the load
    swung 1 m out and pushed sideways (a 3-D swing), bouncing, the jib vibrating; 20 s.
    E = T + V + drive springs + rope is conserved but for the rope's stiffness EA/(L_0 -
    alpha r_B) changing with the drum angle, whose power is integrated (a 2e-6 effect).
    The trapezoidal rule has no numerical dissipation; its energy error is bounded and
    O(h^2): measured 6.5e-6 of the energy put in at h = 2.5 ms, 2.4e-5 at 5 ms. Tolerance
    5e-5 (the 5 ms value with a margin), and the error must fall ~4x when h is halved."""
    P = dataclasses.replace(JibCraneParameters(), rope_damping_ratio=0.0, drag=0.0)
    fp0 = FlexibleJibParameters()
    fp = dataclasses.replace(fp0, material=Material(2.1e11, 8.1e10, 7850.0, 0.0),
                             **{n: DriveSpring(getattr(fp0, n).stiffness, 0.0) for n in DRIVE_NAMES})
    crane = FlexibleJibCrane(P, fp, AT_REST)
    assert crane.rope_damping == 0.0
    q, v = crane.q_static.copy(), np.zeros(crane.n)
    iL = crane.i_load.start
    span = crane.static_outputs["D_z"] - q[iL + 2]
    q[iL] += 1.0                                         # swing 1 m on the rope's sphere ...
    q[iL + 2] = crane.static_outputs["D_z"] - np.sqrt(span**2 - 1.0) - 0.005   # ... 5 mm lower
    v[iL + 1] = 0.3                                      # sideways, m/s
    q[2] += 0.005
    q[4] += 0.003                                        # jib modes (luffing, slewing plane)
    s = crane.static_outputs
    E_static = s["kinetic_energy"] + s["potential_energy"] + s["drive_spring_energy"] + s["rope_energy"]
    drift = []
    for h in (0.0025, 0.005):
        out = crane.simulate(None, 20.0, time_step=h, initial=(q, v), record_every=1)
        assert out["rope_tension_raw"].min() > 0.0       # taut throughout: a smooth problem
        E, power, t = out["energy"], out["rope_stiffness_power"], out["t"]
        work = np.concatenate([[0.0], np.cumsum(0.5 * (power[1:] + power[:-1]) * np.diff(t))])
        drift.append(np.abs(E - E[0] - work).max() / (E[0] - E_static))
    assert E[0] - E_static > 1e3                         # J put in
    assert drift[0] < 5e-5 and drift[1] < 1e-4
    assert drift[1] > 3.0 * drift[0]


@pytest.mark.slow
def test_drive_springs_hold_the_optimised_drive_functions(problem, optimised, tmp_path):
    """(e) drive errors < 0.1 % of the commanded angles on the optimised drives; the
    controlled load on the full model moves < 3 % of the idle one (``verify``, the
    ``ocp verify`` report, from the trajectories.csv table)."""
    from offshore_ocp.devices.jib_crane.problem import trajectory_table
    idle_s = problem.simulate()
    table = trajectory_table(problem, optimised, idle_s)
    report, ctrl, idle = verify(problem.setup.parameters, FlexibleJibParameters(), problem.setup.motion, table)
    full = report["full"]
    for name in DRIVE_NAMES:
        assert full["controlled"]["drive_errors"][name]["relative"] < 1e-3, (name, full["controlled"]["drive_errors"])
    assert full["controlled"]["drive_errors"]["theta"]["max_rad"] > 0     # the springs do give a little
    assert full["idle"]["drive_errors"]["theta"]["relative"] is None      # commanded 0
    c, f = full["controlled"], full["idle"]
    for ax in "xyz":
        assert c[f"{ax}_peak_m"] < 0.03 * f[f"{ax}_peak_m"], ax
    assert f["eta_max"] - f["eta_min"] > 5 * (c["eta_max"] - c["eta_min"])
    # the simplified model's own residual (from the table) is far smaller than the full model's
    assert report["simplified"]["controlled"]["z_peak_m"] < 1e-3 < report["simplified"]["idle"]["z_peak_m"]
    assert report["simplified"]["idle"]["goal"] == pytest.approx(idle_s.objective, rel=1e-3)
    plot_verify(tmp_path / "verify.png", table, ctrl, idle, "test")
    assert (tmp_path / "verify.png").stat().st_size > 10_000


@pytest.mark.slow
def test_drive_functions_from_result_and_table(optimised):
    """Hermite interpolants of the Result reproduce its piecewise-quadratic drives; the
    trajectories.csv columns give the same callable."""
    x = optimised.x
    table = {"t_s": optimised.t, "drum_angle_rad": x["drum_angle"], "drum_speed_rad_s": x["drum_speed"],
             "theta_rad": x["theta"], "theta_rate_rad_s": x["theta_rate"], "gamma_rad": x["gamma"],
             "gamma_rate_rad_s": x["gamma_rate"]}
    a, b = drive_functions_from_result(optimised), drive_functions_from_table(table)
    t = np.linspace(0.0, optimised.t[-1], 777)
    np.testing.assert_array_equal(a(t)[0], b(t)[0])
    ang, rate = a(optimised.t)
    np.testing.assert_allclose(ang[:, 1], x["theta"], atol=1e-14)
    np.testing.assert_allclose(rate[:, 2], x["gamma_rate"], atol=1e-14)
    # between two samples the drive is quadratic (piecewise-constant acceleration): Hermite is exact
    tm = 0.5 * (optimised.t[10] + optimised.t[11])
    dt = optimised.t[11] - optimised.t[10]
    acc = (x["theta_rate"][11] - x["theta_rate"][10]) / dt
    expect = x["theta"][10] + x["theta_rate"][10] * dt / 2 + acc * dt**2 / 8
    assert a([tm])[0][0, 1] == pytest.approx(expect, abs=1e-12)


def test_parameters_round_trip_through_a_full_model_block():
    fp = FlexibleJibParameters(modes=6, pedestal_mass=1.0e4)
    assert FlexibleJibParameters.from_dict(fp.to_dict()) == fp
    fp2 = FlexibleJibParameters.from_dict({"drives": {"theta": {"stiffness": 1.0e9}}, "time_step_s": 0.005})
    assert fp2.theta.stiffness == 1.0e9 and fp2.theta.damping == FlexibleJibParameters().theta.damping
    with pytest.raises(ValueError):
        FlexibleJibParameters.from_dict({"mode": 4})
    with pytest.raises(ValueError):
        FlexibleJibParameters(modes=3)
