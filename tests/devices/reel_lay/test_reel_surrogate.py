import numpy as np
import pytest

from offshore_ocp.devices.reel_lay.drive import ControllerKnowledge
from offshore_ocp.devices.reel_lay.reel import ReelLay, ReelProperties
from offshore_ocp.devices.reel_lay.surrogate import (
    FeatureSpec,
    ReelSurrogate,
    TensionMLP,
    filter_history,
    loss_and_gradient,
    lumped_runs,
    run_features,
    tension_data,
    train_mlp,
)

HIDDEN = (5, 4)


def random_mlp(n_in, hidden, seed=3, spec=None):
    rng = np.random.default_rng(seed)
    sizes = [n_in, *hidden, 1]
    n = sum(a * b + b for a, b in zip(sizes[:-1], sizes[1:])) + n_in
    return TensionMLP(rng.normal(size=n), hidden, rng.normal(size=n_in), 0.5 + rng.random(n_in),
                      1.3e6, 2.0e5, spec)


def test_backprop_matches_finite_differences():
    rng = np.random.default_rng(0)
    U, Y = rng.normal(size=(40, 3)), rng.normal(size=(40, 1))
    n = 3 * 5 + 5 + 5 * 4 + 4 + 4 + 1 + 3
    theta = rng.normal(size=n)
    _, g = loss_and_gradient(theta, U, Y, HIDDEN, l2=1e-2)
    h, fd = 1e-6, np.empty(n)
    for i in range(n):
        e = np.zeros(n)
        e[i] = h
        fd[i] = (loss_and_gradient(theta + e, U, Y, HIDDEN, 1e-2)[0]
                 - loss_and_gradient(theta - e, U, Y, HIDDEN, 1e-2)[0]) / (2 * h)
    assert np.max(np.abs(fd - g)) < 1e-7 * max(1.0, np.max(np.abs(g)))


def test_mlp_fits_a_smooth_function():
    rng = np.random.default_rng(1)
    X = rng.uniform(-2.0, 2.0, size=(400, 2))
    f = lambda X: 1e5 * (np.sin(X[:, 0]) + 0.3 * X[:, 1] ** 2)
    mlp = train_mlp(X, f(X), hidden=(16,), max_iter=800)
    Xt = rng.uniform(-1.8, 1.8, size=(200, 2))
    err = mlp.predict(Xt) - f(Xt)
    # measured 2.2e2 (0.1 % of the 2.9e5 range); a linear fit leaves 3.2e4
    assert np.sqrt(np.mean(err ** 2)) < 1e3


def test_casadi_and_numpy_agree():
    mlp = random_mlp(4, HIDDEN)
    X = np.random.default_rng(2).normal(size=(20, 4))
    F = mlp.function()
    Tc = np.array([float(F(x)) for x in X])
    assert np.max(np.abs(Tc - mlp.predict(X))) < 1e-10 * 1.3e6


def test_filter_history_is_exact_for_a_ramp():
    dt, tau = 0.02, 0.7
    t = np.arange(0.0, 5.0, dt)
    z = filter_history(0.3 * t, dt, tau)        # z' = (0.3 t - z) / tau, z(0) = 0
    exact = 0.3 * (t - tau * (1.0 - np.exp(-t / tau)))
    assert np.max(np.abs(z - exact)) < 1e-12


@pytest.fixture(scope="module")
def lay():
    return ReelLay(n_segments=10, reel=ReelProperties(ramp_s=10.0))


def test_model_matches_features_and_holds_the_steady_state(lay):
    spec = FeatureSpec((0.5, 2.0), (1.0,))
    mlp = random_mlp(len(spec.names), HIDDEN, spec=spec)
    mlp = mlp.anchored(np.zeros(len(spec.names)), lay.T0)     # T(steady state) = T0
    model = ReelSurrogate(lay, mlp).casadi_model()
    xdot = np.asarray(model.rhs(0.0, model.x0, 0.0, lay.parameters(0.0))).ravel()
    assert np.max(np.abs(xdot[1:])) < 1e-12 and xdot[0] == pytest.approx(lay.omega0)
    # at some state in waves, the model's tension is the MLP's at the features of that state
    x = np.r_[0.0, 1.3 * lay.omega0, 0.2, 0.1, -0.05, 0.3]
    t, p = 13.7, lay.parameters(3.0, 8.0)
    y = dict(zip(model.output_names, np.asarray(model.outputs(t, x, 1e5, p)).ravel()))
    feats = np.r_[y["top_along"], y["top_along_rate"], y["psi"], y["psi_dot"], y["psi_ddot"],
                  y["top_along"] - x[3], y["top_along"] - x[4], y["tip_normal"] - x[5]]
    assert y["top_tension"] == pytest.approx(mlp.predict(feats)[0], rel=1e-12)
    J, r = lay.reel.inertia, lay.reel.radius
    xdot = np.asarray(model.rhs(t, x, 1e5, p)).ravel()
    assert J * xdot[1] == pytest.approx(r * y["top_tension"] - y["brake_moment"] - 1e5 + y["inertial_torque"])


def test_small_surrogate_held_out_error(lay, tmp_path):
    spec = FeatureSpec((0.5, 2.0, 8.0), (1.0, 4.0))
    runs = lumped_runs(lay, [(2.0, 8.0), (3.0, 10.0), (2.0, 10.0), (3.0, 8.0)], modes=("passive",), t_end=30.0)
    X, T = tension_data(lay, runs, spec, every=5)
    mlp = train_mlp(X, T, hidden=(16,), spec=spec, max_iter=400, anchor=(np.zeros(X.shape[1]), lay.T0))
    held = lumped_runs(lay, [(2.5, 9.0)], modes=("passive",), t_end=30.0)[0][2]
    Xh, Th = run_features(lay, held, spec)
    err = mlp.predict(Xh) - Th
    # measured (seed 0): RMS 3.8 kN, max 15.1 kN on a 357 kN swing (seeds 1-3: 3.6-4.4, 11.9-15.0)
    assert np.sqrt(np.mean(err ** 2)) < 6e3
    assert np.max(np.abs(err)) < 25e3
    mlp.save(tmp_path / "w.npz")
    back = TensionMLP.load(tmp_path / "w.npz")
    assert back.spec == spec and back.hidden == mlp.hidden
    assert np.array_equal(back.predict(Xh), mlp.predict(Xh))


def test_moment_unit_scales_the_control(lay):
    spec = FeatureSpec((1.0,), (2.0,))
    sur = ReelSurrogate(lay, random_mlp(len(spec.names), HIDDEN, spec=spec))
    a, b = sur.casadi_model(), sur.casadi_model(moment_unit=1e6)
    assert b.u.names == ("M_drive_MNm",) and a.u.names == ("M_drive",)
    x, p = np.r_[0.0, lay.omega0, 0.1, 0.05, 0.02], lay.parameters(2.0, 9.0)
    assert np.allclose(np.asarray(a.rhs(3.0, x, 2.5e5, p)), np.asarray(b.rhs(3.0, x, 0.25, p)), rtol=1e-12, atol=0)


def test_surrogate_loop_compiled_equals_stepped(lay):
    """The surrogate's closed loop, compiled over the run and stepped from Python, with a
    measurement delay: the same period Function, the same bits."""
    spec = FeatureSpec((1.0,), (2.0,))
    mlp = random_mlp(len(spec.names), HIDDEN, spec=spec).anchored(np.zeros(len(spec.names)), lay.T0)
    sur = ReelSurrogate(lay, mlp)
    knowledge = ControllerKnowledge(1.1, 0.9, 0.04)
    cases = [(3.0, 8.0), (1.0, 10.0)]
    _, compiled = sur.run("active", cases, knowledge, t_end=4.0)
    _, stepped = sur.run("active", cases, knowledge, t_end=4.0, stepped=True)
    for a, b in zip(compiled, stepped):
        assert all(np.array_equal(a[name], b[name]) for name in a)
    assert np.ptp(compiled[0]["drive_moment"]) > 0.0                    # the drive acted
