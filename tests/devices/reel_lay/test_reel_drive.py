"""Reel drive (section 10.4): limits, controllers, the compiled loop, metrics, the claims."""
import numpy as np
import pytest

from offshore_ocp.control.pid import PID, pi_step_expr
from offshore_ocp.devices.reel_lay.drive import ControllerKnowledge
from offshore_ocp.devices.reel_lay.loop import ReelLoop
from offshore_ocp.devices.reel_lay.metrics import delta_force, delta_omega_pct, time_at_limits
from offshore_ocp.devices.reel_lay.reel import (
    DriveLimits,
    ReelLay,
    ReelProperties,
    brake_moment,
    drive_moment_limits,
    vessel_motion,
    wave_ramp,
)

REFERENCE = [(4.0, 8.0)]


@pytest.fixture(scope="module")
def lay():
    return ReelLay(n_segments=10, reel=ReelProperties(ramp_s=10.0))


@pytest.fixture(scope="module")
def loop(lay):
    return ReelLoop(lay, t_end=50.0)


@pytest.fixture(scope="module")
def reference(loop):
    return {mode: loop.run(mode, REFERENCE)[0] for mode in ("passive", "active", "velocity")}


# ---------------------------------------------------------------- pieces
def test_metrics_formulas():
    omega = np.array([0.07, 0.10, 0.03, 0.07])
    assert delta_omega_pct(omega, 0.07) == pytest.approx(100.0)           # (10.73)
    U = np.array([1300.0, 1450.0, 1100.0, 1300.0])
    assert delta_force(U) == pytest.approx(200.0)                         # (10.74): the dip
    assert delta_force(np.array([1300.0, 1450.0, 1250.0])) == pytest.approx(150.0)
    assert time_at_limits([0.0, 5.0, 5.0, -2.0], [-2.0] * 4, [5.0] * 4, 0.1) == pytest.approx(0.3)


def test_wave_ramp_is_c2_and_motion_derivatives(lay):
    r, dr, ddr = wave_ramp(np.array([0.0, 10.0, 20.0]), 10.0)
    assert np.allclose(r, [0, 1, 1]) and np.allclose(dr, 0) and np.allclose(ddr, 0)
    t, h = 3.7, 1e-4
    psi = lambda s: vessel_motion(s, 4.0, 8.0, 10.0)[0]
    _, dpsi, ddpsi = vessel_motion(t, 4.0, 8.0, 10.0)
    assert dpsi == pytest.approx((psi(t + h) - psi(t - h)) / (2 * h), rel=1e-6)
    assert ddpsi == pytest.approx((psi(t + h) - 2 * psi(t) + psi(t - h)) / h ** 2, rel=1e-4)
    # the tip's pay-out kinematics: derivatives along the pipe
    s = lambda a: lay.tip_along(psi(a), 0.0, 0.0)[0]
    _, ds, dds = lay.tip_along(psi(t), dpsi, ddpsi)
    assert ds == pytest.approx((s(t + h) - s(t - h)) / (2 * h), rel=1e-6)
    assert dds == pytest.approx((s(t + h) - 2 * s(t) + s(t - h)) / h ** 2, rel=1e-3)
    # 28 m per radian along the pipe: ~2 m at 4 deg, the figure the module docstring quotes
    assert abs(lay.tip_along(np.radians(4.0), 0, 0)[0]) == pytest.approx(1.9, abs=0.15)


def test_drive_limits_and_brakes():
    r, P, F = 8.0, 670e3, 2000e3
    lo, hi = drive_moment_limits(0.1, 10.3e6, r, P, F)
    assert hi == pytest.approx(r * F - 10.3e6)                            # structure force binds
    assert lo == pytest.approx(-P / np.sqrt(0.1 ** 2 + 1e-6))            # power binds
    assert brake_moment(-0.2, 1e7, 0.005) == pytest.approx(-1e7, rel=1e-9)  # friction opposes slip
    assert brake_moment(-0.2, 1e7, 0.0) == pytest.approx(1e7)             # constant moment


def test_pi_step_expr_matches_pid_class():
    rng = np.random.default_rng(3)
    kp, ki, dt = 2.0, 1.5, 0.02
    pid = PID(kp, ki, 0.0, dt)
    integral = 0.0
    for _ in range(300):
        r, y = rng.normal(), rng.normal()
        lo, hi = -0.5 - rng.random(), 0.5 + rng.random()
        pid.bias = bias = rng.normal() * 0.3
        u_ref = pid.update(r, y, u_min=lo, u_max=hi)
        u, integral, _ = pi_step_expr(integral, r, y, lo, hi, kp, ki, dt, bias)
        assert float(u) == pytest.approx(u_ref, abs=1e-12)
        assert float(integral) == pytest.approx(pid.integral, abs=1e-12)


# ---------------------------------------------------------------- the reel in closed loop
@pytest.mark.parametrize("mode", ["passive", "active", "velocity"])
def test_compiled_loop_equals_stepped_loop(lay, mode):
    """Each mode's period Function compiled over the run (mapaccum, mapped over two seas)
    and stepped from Python, exact and wrong knowledge (a 0.1 s delay): the same bits."""
    loop = ReelLoop(lay, t_end=6.0)
    params = np.column_stack([lay.parameters(4.0, 8.0), lay.parameters(2.0, 10.0)])
    for knowledge in (None, ControllerKnowledge(1.1, 0.9, 0.1)):
        compiled = loop.outputs(mode, params, knowledge)
        stepped = loop.outputs(mode, params, knowledge, stepped=True)
        assert all(np.array_equal(a, b) for a, b in zip(compiled, stepped)), (mode, knowledge)
    assert not np.array_equal(compiled[0][0], compiled[0][1])             # two different seas


def test_passive_loop_matches_cvodes(lay, loop, reference):
    """The 50 Hz loop's RK4 (2 substeps) against an adaptive integrator, passive brake."""
    ref = lay.simulate(20.0, dt=0.02, amplitude_deg=4.0, period=8.0)
    run = reference["passive"]
    n = ref["t"].size - 1
    err = np.abs(run.y["top_tension"][:n] - ref["top_tension"][:n]).max()
    assert err < 0.005 * lay.T0
    assert np.abs(run.y["reel_speed"][:n] - ref["reel_speed"][:n]).max() < 1e-3


def test_calm_water_steady_state_holds_for_every_mode(lay):
    calm = ReelLoop(lay, t_end=10.0)
    for mode in ("passive", "active", "velocity"):
        run = calm.run(mode, [(0.0, 8.0)])[0]
        assert np.abs(run.y["reel_speed"] - lay.omega0).max() < 1e-6 * lay.omega0
        assert np.abs(run.y["top_tension"] - lay.T0).max() < 1e-3 * lay.T0


def test_active_drive_cuts_dynamic_force_more_than_three_times(reference):
    """The document's claim, on the reference sea with an exactly known plant."""
    p, a = reference["passive"].metrics, reference["active"].metrics
    assert p["delta_U_F_kN"] / a["delta_U_F_kN"] > 3.0                    # measured 12.8x
    # the reel has to follow the ramp tip along the pipe: its speed swings *more*
    assert a["delta_omega_E_pct"] > p["delta_omega_E_pct"]


def test_drive_never_exceeds_its_limits(lay, reference):
    for mode in ("active", "velocity"):
        y = reference[mode].y
        assert np.abs(y["drive_power"]).max() <= lay.limits.power * (1 + 1e-6)
        assert np.abs(y["structure_force"]).max() <= lay.limits.force * (1 + 1e-6)


def test_speed_pi_alone_makes_the_tension_worse(reference):
    p, v = reference["passive"].metrics, reference["velocity"].metrics
    assert v["delta_U_F_kN"] > 2.0 * p["delta_U_F_kN"]                    # measured 3.2x worse
    assert v["time_at_limits_s"] > 1.0


def test_controller_errors_erode_the_gain(loop, reference):
    """Inertia +10 %, lever -10 %, 0.1 s delay: the gain drops below the 3x claim."""
    p = reference["passive"].metrics["delta_U_F_kN"]
    exact = reference["active"].metrics["delta_U_F_kN"]
    wrong = loop.run("active", REFERENCE, ControllerKnowledge(1.1, 0.9, 0.1))[0].metrics["delta_U_F_kN"]
    assert wrong > 3.0 * exact
    assert 1.2 < p / wrong < 3.0                                         # measured 1.76x


def test_all_electric_reading_runs_away(lay):
    """No brake: 670 kW cannot hold 1287 kN at 2000 m/h (715 kW), even in calm water."""
    electric = ReelLay(reel=lay.reel, pipeline=lay.pipe,
                       limits=DriveLimits(reading="all-electric"))
    run = ReelLoop(electric, t_end=15.0).run("active", [(0.0, 8.0)])[0]
    assert run.y["reel_speed"].max() > 2.0 * electric.omega0
    assert run.y["top_tension"].min() < 0.5 * electric.T0
    assert np.abs(run.y["drive_power"]).max() == pytest.approx(670e3, rel=1e-3)


def test_friction_brake_cannot_turn_the_reel_back(lay):
    friction = ReelLay(reel=ReelProperties(ramp_s=10.0, brake="friction"), pipeline=lay.pipe)
    run = ReelLoop(friction, t_end=50.0).run("passive", REFERENCE)[0]
    assert run.y["reel_speed"].min() > -0.01
    assert run.metrics["delta_U_F_kN"] > 3 * 343.0                      # tension follows the tip
