"""Closed-loop heave compensation: the pulley input, the predictors, the
receding-horizon problem on three solvers, and the loop against analytic limits."""

import casadi as ca
import numpy as np
import pytest
from conftest import problem_data

from offshore_ocp.control.drive_limits import clamped_acceleration as clamp_acceleration
from offshore_ocp.control.prediction import AutoregressivePredictor, PerfectPreview
from offshore_ocp.control.prediction.autoregressive import fit_ar, prediction_matrix
from offshore_ocp.devices.aframe import simulate as aframe_simulate
from offshore_ocp.devices.aframe.loop import HeaveScenario, MruRecord, heave_metrics
from offshore_ocp.devices.aframe.model import AFrameParameters, aframe_model
from offshore_ocp.io.config import parse_config
from offshore_ocp.motion import HarmonicSeries, VesselMotion
from offshore_ocp.motion.irregular import point_kinematics
from offshore_ocp.motion.pulley_input import PulleyInput, interval_inputs

H = 0.1
PARAMS = AFrameParameters(pulley=(38.0, 0.0, 13.0), drum_centre=(21.0, 0.0, 4.0),
                          load_start=(38.0, 0.0, -300.0))
MOTION = VesselMotion(heave=HarmonicSeries(0.0, (1.5,), (2 * np.pi / 9,), (0.3,)),
                      pitch=HarmonicSeries(0.0, (0.02,), (2 * np.pi / 7,), (1.0,)))


def config(**closed_loop):
    data = problem_data("aframe_mpc.yaml")
    data["closed_loop"].update(closed_loop)
    return parse_config(data)


def test_pulley_input_reproduces_the_symbolic_motion():
    """The Hermite-fed model's right-hand side equals the one moved by the symbolic vessel
    motion at the nodes, and inside the interval within the h^4 interpolation error."""
    exact = aframe_model(PARAMS, MOTION)
    fed = aframe_model(PARAMS, PulleyInput(PARAMS.pulley, H))
    t0 = 3.0
    r, v, _ = point_kinematics(MOTION, [t0, t0 + H], PARAMS.pulley)
    q = interval_inputs(r, v)[:, 0]
    x = exact.x0.copy()
    x[5] = 0.3
    for tau, tol in ((0.0, 1e-9), (H / 2, 1e-4), (H, 1e-9)):
        a = np.asarray(exact.rhs(t0 + tau, x, [0.2], exact.param_values)).ravel()
        b = np.asarray(fed.rhs(tau, x, [0.2], np.r_[fed.param_values[:3], q])).ravel()
        assert np.abs(a - b).max() < tol, tau
    mid = point_kinematics(MOTION, [t0 + H / 2], PARAMS.pulley)[0][0]
    # (h/2)^4/24 |r''''| bound: |r''''| < 1.5 (2 pi/9)^4 + 38 * 0.02 (2 pi/7)^4 ~ 0.88 m/s^4
    fedp = PulleyInput(PARAMS.pulley, H)
    f = ca.Function("s", [fedp.symbols], [fedp.pulley(H / 2)])
    assert np.abs(np.asarray(f(q)).ravel() - mid).max() < H**4 / 384 * 0.9


def test_ar_model_predicts_a_sinusoid_exactly():
    """A sampled sinusoid obeys x_k = 2 cos(w h) x_{k-1} - x_{k-2}: AR(2) recovers it and
    predicts 50 steps ahead to round-off; the prediction matrix equals the recursion."""
    w, h = 0.7, 0.1
    t = np.arange(400) * h
    x = 0.8 * np.sin(w * t + 0.4)
    a = fit_ar(x, 2)
    assert a == pytest.approx([2 * np.cos(w * h), -1.0], abs=1e-9)
    M = prediction_matrix(a, 50)
    future = M @ x[299:297:-1]
    assert np.abs(future - x[300:350]).max() < 1e-8
    pos = np.column_stack([x, np.zeros_like(x), 0.5 * x])
    vel = np.column_stack([0.8 * w * np.cos(w * t + 0.4), np.zeros_like(x), 0.4 * w * np.cos(w * t + 0.4)])
    pred = AutoregressivePredictor(pos, vel, h, order=4, window=200)
    p, v = pred.predict(250, 30)
    assert np.abs(p - pos[250:281]).max() < 1e-7         # the still axis is held, too
    assert np.abs(v - vel[250:281]).max() < 1e-7
    assert pred.fits == 1
    with pytest.raises(ValueError, match="past the record"):
        PerfectPreview(pos, vel).predict(390, 30)


def test_clamp_acceleration_keeps_both_limits():
    assert clamp_acceleration(5.0, 0.0, 0.1, 2.5, 2.0) == 2.0
    assert clamp_acceleration(2.0, 2.45, 0.1, 2.5, 2.0) == pytest.approx(0.5)    # speed limit next step
    assert clamp_acceleration(-3.0, -2.45, 0.1, 2.5, 2.0) == pytest.approx(-0.5)
    assert clamp_acceleration(0.3, 1.0, 0.1, 2.5, 2.0) == 0.3


def test_efficiency_is_one_minus_the_std_ratio():
    sc = HeaveScenario(MOTION, PARAMS, duration_s=10.0, settle_s=0.0)
    t = np.linspace(0, 20 * np.pi, 2000, endpoint=False)     # whole periods: equal stds
    pz = np.sin(t)
    y = {"load_z": -300 + 0.1 * np.sin(t + 1.0), "rope_speed": 0 * t, "rope_acceleration": 0 * t,
         "rope_tension_raw": 1e6 + 0 * t}
    m = heave_metrics(sc, t, y, pz)
    assert m["efficiency"] == pytest.approx(0.9, abs=1e-12)
    assert not m["limits_violated"]


@pytest.fixture(scope="module")
def instant():
    """One horizon problem (the file's MPC) at one sea state, solved by each solver, from a
    consistent state: the load at rest at its target, the drum paying out what the
    pulley's displacement and velocity along the rope need."""
    cfg = config()
    sc = aframe_simulate.scenario(cfg)
    mru = MruRecord.of(sc, margin_s=15.0)
    o = mru.offset + 100
    N = 30
    d = interval_inputs(mru.position[o:o + N + 1], mru.velocity[o:o + N + 1])
    x = np.asarray(aframe_model(PARAMS, PulleyInput(PARAMS.pulley, H)).x0, float)
    rope = mru.position[o] - x[:3]
    length = np.linalg.norm(rope)
    x[6] = -(length - np.linalg.norm(np.asarray(PARAMS.pulley) - x[:3])) / PARAMS.drum_radius
    x[7] = -(rope / length) @ mru.velocity[o] / PARAMS.drum_radius
    out = {}
    gn = config(mpc={"hessian": "gauss-newton"})
    for solver, c in (("ipopt", cfg), ("fatrop", cfg), ("sqp", cfg), ("sqp-gauss-newton", gn)):
        rh = aframe_simulate.receding_horizon(c, solver.split("-")[0])
        u, info = rh.solve(x, d)
        u2, info2 = rh.solve(x, d)                   # warm start from the same data
        out[solver] = (u, info, info2, rh.predicted())
    return out


def test_three_solvers_agree_on_the_horizon_problem(instant):
    u_ref = instant["sqp"][0]
    for solver, (u, info, _, (xs, us)) in instant.items():
        assert info["success"], (solver, info["status"])
        assert abs(u_ref[0]) < 1.5                          # not on the bound: a real comparison
        # to the solvers' tolerance (1e-6 on the scaled problem): fatrop and both SQPs agree
        # to 1e-6, IPOPT (from the rollout start) stops 1.3e-4 away
        assert u == pytest.approx(u_ref, abs=5e-4), solver
        if solver != "ipopt":
            assert u == pytest.approx(u_ref, abs=1e-5), solver
        assert np.abs(us).max() <= 2.0 + 1e-6               # rope acceleration bound
        assert np.abs(xs[7]).max() <= 2.5 + 1e-6            # rope speed bound


def test_shifted_warm_start_is_nearly_free(instant):
    """Re-solving the same problem from its shifted solution takes few iterations
    (the shift is not the solution, so more than zero)."""
    for solver in ("ipopt", "sqp", "sqp-gauss-newton"):
        assert instant[solver][2]["iterations"] <= instant[solver][1]["iterations"], solver


def test_perfect_preview_on_the_exact_plant_compensates_fully():
    """No mismatch, no delay, no noise, the future known: the residual is the
    discretisation's (measured 99.99 %); the limits hold on the plant. With the file's
    Gauss-Newton Hessian the first, cold solve ends on sqpmethod's minimum step
    (Search_Direction_Becomes_Too_Small after 21 iterations, counted as failed); every
    warm-started one converges."""
    cfg = config(duration_s=40.0, delay_s=0.0, plant={"rope_stiffness_factor": 1.0, "load_mass_factor": 1.0},
                 mru_noise={"position_m": 0.0, "velocity_m_s": 0.0, "acceleration_m_s2": 0.0})
    _, s = aframe_simulate.simulate(cfg, "mpc", predictor="perfect")
    assert s["efficiency"] > 0.995
    assert not s["limits_violated"]
    assert s["failed_solves"] <= 1


@pytest.fixture(scope="module")
def mismatched():
    """The file's scenario (mismatch, 0.1 s delay, MRU noise) over 60 s, three controllers."""
    cfg = config(duration_s=60.0)
    sc = aframe_simulate.scenario(cfg)
    mru = MruRecord.of(sc, margin_s=15.0)
    return {c: aframe_simulate.simulate(cfg, c, mru=mru)[1] for c in ("mpc", "pid", "open-loop")}


@pytest.mark.slow
def test_closed_loops_against_the_mismatched_plant(mismatched):
    """Measured over 60 s: MPC (AR predictor) 96.3 %, PID 93.6 %, open loop 97.5 %. The
    bars are a few points below, and the MPC must beat the PID."""
    mpc, pid, ol = (mismatched[c] for c in ("mpc", "pid", "open-loop"))
    assert mpc["efficiency"] > 0.94
    assert pid["efficiency"] > 0.90
    assert ol["efficiency"] > 0.94
    assert mpc["efficiency"] > pid["efficiency"]
    for s in (mpc, pid, ol):
        assert not s["limits_violated"]
        assert s["peak_rope_speed_m_s"] <= 2.5 + 1e-9 and s["peak_rope_acceleration_m_s2"] <= 2.0 + 1e-9
        assert s["min_rope_tension_kN"] > 0                  # the rope never went slack
    # the open loop knows the sea exactly; on the nominal plant it is as good as perfect MPC
    assert ol["planned_on_nominal_plant"]["efficiency"] > 0.995


def test_the_delay_is_seen_by_the_controller():
    """A 0.1 s measurement delay costs the feedforward PID efficiency (its extrapolation
    by the measured acceleration is not exact)."""
    fast = config(duration_s=40.0, delay_s=0.0)
    slow = config(duration_s=40.0, delay_s=0.3)
    e0 = aframe_simulate.simulate(fast, "pid")[1]["efficiency"]
    e3 = aframe_simulate.simulate(slow, "pid")[1]["efficiency"]
    assert e3 < e0 - 0.01


def test_a_failed_solve_follows_the_last_converged_plan():
    """Stub horizon: the first solve converges with the plan u = 0.1, 0.2, 0.3; the next
    two fail. The controller applies 0.1, then the plan's 0.2 and 0.3 (one interval on
    each step), not the failed solves' answers."""
    from types import SimpleNamespace

    from offshore_ocp.control.heave_controllers import MpcController

    class Stub:
        N = 3
        fixed_values = np.zeros(0)
        fixed_index = np.zeros(0, dtype=int)
        stage_index = np.zeros(1, dtype=int)
        model = SimpleNamespace(nu=1)
        calls = 0

        def solve(self, x, d):
            self.calls += 1
            ok = self.calls == 1
            return np.array([0.1 if ok else 9.0]), {"success": ok}

        def predicted(self):
            return None, np.array([[0.1, 0.2, 0.3]])

    pred = SimpleNamespace(predict=lambda k, n: (np.zeros((n + 1, 1)), np.zeros((n + 1, 1))))
    ctrl = MpcController(Stub(), pred, None, 0, ("x",), lambda x, u: u,
                         lambda v, r: np.zeros((1, v.shape[0] - 1)))
    applied = [float(ctrl(k, {"x": 0.0})[0]) for k in range(3)]
    assert applied == [0.1, 0.2, 0.3]
    assert ctrl.failures == 2 and ctrl.fallbacks == 2
