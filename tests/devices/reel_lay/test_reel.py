import numpy as np
import pytest

from offshore_ocp.devices.reel_lay.reel import ReelLay, inertial_torque, lay_power, tip_kinematics, vessel_motion


@pytest.fixture(scope="module")
def reel():
    return ReelLay(n_segments=8)


def test_power_figure():
    P = lay_power(1.3e6, 2000.0)
    assert P == pytest.approx(1.3e6 * 2000.0 / 3600.0)
    assert P == pytest.approx(722.2e3, rel=1e-3)      # "about 720 kW"
    assert abs(P - 720e3) / 720e3 < 0.01


def test_passive_steady_state_numbers(reel):
    ss = reel.passive_steady_state()
    assert ss["lay_speed_m_per_h"] == pytest.approx(2000.0)
    assert ss["omega"] == pytest.approx(2000.0 / 3600.0 / 8.0)
    assert ss["M_brake"] == pytest.approx(8.0 * reel.T0)
    assert reel.T0 == pytest.approx(1.3e6, rel=0.05)
    assert ss["power"] == pytest.approx(lay_power(reel.T0, 2000.0))


def test_no_wave_steady_state_holds(reel):
    ss = reel.passive_steady_state()
    r = reel.simulate(10.0, dt=0.5, amplitude_deg=0.0)
    assert np.max(np.abs(r["reel_speed"] - ss["omega"])) < 1e-6 * ss["omega"]
    assert np.max(np.abs(r["top_tension"] - reel.T0)) < 1e-4 * reel.T0
    assert np.max(np.abs(r["x"][:, -1])) < 1e-6           # no excess pay-out
    theta = r["x"][:, -3]
    assert theta[-1] == pytest.approx(ss["omega"] * 10.0, rel=1e-6)


def test_model_rhs_zero_at_steady_state(reel):
    m = reel.casadi_model()
    xdot = np.asarray(m.rhs(0.0, m.x0, 0.0, reel.parameters(0.0))).ravel()
    ss = reel.passive_steady_state()
    assert xdot[-3] == pytest.approx(ss["omega"])
    assert abs(xdot[-2]) < 1e-9 and abs(xdot[-1]) < 1e-12
    assert np.max(np.abs(xdot[:-3])) < 1e-6


def test_inertial_torque_sign_and_value(reel):
    assert inertial_torque(0.01, 3e7) == pytest.approx(-3e5)
    assert inertial_torque(-0.02, 3e7) == pytest.approx(6e5)
    # inside the model: J omega' = r_R T_top - M_brake - M_drive - J psi''
    m = reel.casadi_model()
    t = 1.3
    Mb, Md = m.param_values[0], 2.0e5
    xdot = np.asarray(m.rhs(t, m.x0, Md, reel.parameters(4.0))).ravel()
    y = dict(zip(m.output_names, np.asarray(m.outputs(t, m.x0, Md, reel.parameters(4.0))).ravel()))
    _, _, ddpsi = vessel_motion(t, 4.0, 8.0)
    assert y["inertial_torque"] == pytest.approx(-3e7 * ddpsi)
    J = reel.reel.inertia
    assert J * xdot[-2] == pytest.approx(8.0 * y["top_tension"] - Mb - Md - J * ddpsi, rel=1e-9)


def test_vessel_motion_and_tip_kinematics(reel):
    psi, dpsi, ddpsi = vessel_motion(2.0, 4.0, 8.0)            # t = T/4
    assert psi == pytest.approx(np.radians(4.0))
    assert dpsi == pytest.approx(0.0, abs=1e-12)
    assert ddpsi == pytest.approx(-np.radians(4.0) * (2 * np.pi / 8.0) ** 2)
    x, z, vx, vz = tip_kinematics(0.0, 0.0, reel.centre)
    assert np.allclose([x, z], reel.tip0)
    assert np.allclose(reel.tip0 - reel.centre, [-30.0, 15.0])
    # velocity = d(position)/dpsi * psi'
    h, p, dp = 1e-6, 0.05, 0.3
    xp, zp, _, _ = tip_kinematics(p + h, 0.0, reel.centre)
    xm, zm, _, _ = tip_kinematics(p - h, 0.0, reel.centre)
    _, _, vx, vz = tip_kinematics(p, dp, reel.centre)
    assert vx == pytest.approx((xp - xm) / (2 * h) * dp, rel=1e-6)
    assert vz == pytest.approx((zp - zm) / (2 * h) * dp, rel=1e-6)
    # positive psi lowers the (aft) tip
    assert tip_kinematics(0.05, 0.0, reel.centre)[1] < reel.tip0[1]


def test_waves_with_passive_brake_oscillate(reel):
    ss = reel.passive_steady_state()
    r = reel.simulate(32.0, dt=0.1, amplitude_deg=4.0)
    late = r["t"] >= 16.0
    T, w = r["top_tension"][late], r["reel_speed"][late]
    assert 0.5 * np.ptp(T) > 0.05 * reel.T0           # tension oscillates (> 5 %)
    assert 0.5 * np.ptp(w) > 0.2 * ss["omega"]          # reel speed oscillates
    assert np.all(np.isfinite(r["x"]))
    # the mean reel speed stays near the lay speed (excess pay-out bounded)
    assert np.max(np.abs(r["x"][:, -1])) < 5.0
