"""Lumped-mass reel-lay pipeline: properties, statics vs catenary, convergence, dynamics."""
import casadi as ca
import numpy as np
import pytest

from offshore_ocp.devices.reel_lay.pipeline import (
    Pipeline,
    PipeProperties,
    catenary_from_layback,
    catenary_from_top_tension,
    elastic_catenary_from_length,
    nominal_config,
)

PIPE = PipeProperties()
W = PIPE.submerged_weight


@pytest.fixture(scope="module")
def nominal40():
    cfg, cat = nominal_config(40)
    pl = Pipeline(cfg)
    return cfg, cat, pl, pl.solve_static()


@pytest.fixture(scope="module")
def nominal20():
    cfg, _ = nominal_config(20)
    pl = Pipeline(cfg)
    return cfg, pl, pl.solve_static()


def _resting_height(cfg):
    return -cfg.seabed.depth - W / cfg.seabed.stiffness


def test_pipe_properties_from_geometry():
    # 12.75 in x 19.1 mm: quoted EA ~3.8e9 N, 147 kg/m, ~580 N/m submerged
    assert PIPE.steel_area == pytest.approx(0.25 * np.pi * (0.3239 ** 2 - 0.2857 ** 2))
    assert PIPE.EA == pytest.approx(3.8e9, rel=0.02)              # 3.786e9
    assert PIPE.mass_per_length == pytest.approx(147.0, rel=0.03)  # 143.6 (bare steel)
    assert W == pytest.approx(580.0, rel=0.01)                     # 579.9


def test_analytic_catenary_helpers():
    cat = catenary_from_top_tension(1.3e6, 300.0, W)
    assert cat["H"] + W * 300.0 == pytest.approx(1.3e6)
    back = catenary_from_layback(cat["layback"], 300.0, W)
    assert back["H"] == pytest.approx(cat["H"], rel=1e-8)
    el = elastic_catenary_from_length(1320.0, 1266.0, 300.0, W, 1e16)  # ~inextensible
    assert el["top_tension"] == pytest.approx(el["H"] + W * 300.0, rel=1e-6)


def test_static_matches_catenary_n40(nominal40):
    cfg, cat, pl, st = nominal40
    h = cfg.top[1] - _resting_height(cfg)
    ref = elastic_catenary_from_length(cfg.length, cfg.top[0], h, W, PIPE.EA)
    assert st["residual"] < 1e-3 * W * pl.l0
    # nominal ~1300 kN (measured 1299.5 kN), top angle ~30 deg from horizontal
    assert st["top_tension"] == pytest.approx(1.3e6, rel=0.02)
    assert st["top_tension"] == pytest.approx(ref["top_tension"], rel=0.02)
    assert st["top_horizontal"] == pytest.approx(ref["H"], rel=0.02)
    # T_top = H + w h for a catenary touching down tangentially (model's own H)
    assert st["top_tension"] == pytest.approx(st["top_horizontal"] + W * h, rel=0.02)
    assert st["top_angle_deg"] == pytest.approx(ref["top_angle_deg"], abs=0.5)
    assert st["layback"] == pytest.approx(ref["layback"], rel=0.02)
    # shape: suspended nodes on z = z_td + a (cosh((x - x_td)/a) - 1)
    nodes = st["nodes"]
    x_td, a = ref["touchdown_x"], ref["a"]
    z_ref = _resting_height(cfg) + np.where(
        nodes[:, 0] > x_td, a * (np.cosh((nodes[:, 0] - x_td) / a) - 1.0), 0.0)
    assert np.max(np.abs(nodes[:, 1] - z_ref)) < 0.02 * h
    # the lying part rests on the seabed with penetration ~ w/k_soil
    lying = nodes[nodes[:, 0] < x_td - pl.l0]
    assert np.allclose(lying[:, 1], _resting_height(cfg), atol=0.01)


def test_static_converges_in_n(nominal40):
    _, _, _, st40 = nominal40
    cfg10, _ = nominal_config(10)
    st10 = Pipeline(cfg10).solve_static()
    # measured: 1305.0 kN (N=10) vs 1299.5 kN (N=40), 0.4 %
    assert st10["top_tension"] == pytest.approx(st40["top_tension"], rel=0.05)
    assert st10["top_horizontal"] == pytest.approx(st40["top_horizontal"], rel=0.05)


def test_casadi_model_rest_state(nominal20):
    cfg, pl, st = nominal20
    x0 = np.r_[st["q"], np.zeros_like(st["q"])]
    model = pl.casadi_model(x0=x0)
    u = np.r_[cfg.top, 0.0, 0.0]
    xdot = np.asarray(model.rhs(0.0, x0, u, [])).ravel()
    assert np.max(np.abs(xdot)) < 1e-6
    y = np.asarray(model.outputs(0.0, x0, u, [])).ravel()
    assert y[0] == pytest.approx(st["top_segment_tension"], rel=1e-9)


def test_dynamic_equilibrium_no_drift(nominal20):
    cfg, pl, st = nominal20
    q0 = st["q"]
    top = np.asarray(cfg.top)
    ts, xs, T = pl.simulate(q0, np.zeros_like(q0), lambda t: (top[0], top[1], 0.0, 0.0),
                            20.0, dt=0.5)
    n2 = q0.size
    assert np.max(np.abs(xs[:, :n2] - q0)) < 1e-5       # measured ~1e-9 m
    assert np.max(np.abs(T - T[0])) < 1e-3 * T[0]


def _along_pipe_motion(top, angle_deg, amplitude, period=8.0, ramp=16.0):
    d = np.array([np.cos(np.radians(angle_deg)), np.sin(np.radians(angle_deg))])
    om = 2 * np.pi / period

    def motion(t):
        r = ca.if_else(t < ramp, 0.5 * (1 - ca.cos(np.pi * t / ramp)), 1.0)
        rd = ca.if_else(t < ramp, 0.5 * np.pi / ramp * ca.sin(np.pi * t / ramp), 0.0)
        s = amplitude * r * ca.sin(om * t)
        sd = amplitude * (rd * ca.sin(om * t) + r * om * ca.cos(om * t))
        return (top[0] + s * d[0], top[1] + s * d[1], sd * d[0], sd * d[1])

    return motion


def test_sinusoidal_top_motion_tension_oscillation(nominal20):
    cfg, pl, st = nominal20
    q0 = st["q"]
    top = np.asarray(cfg.top)
    amps = []
    for A in (0.02, 0.04):
        ts, _, T = pl.simulate(q0, np.zeros_like(q0),
                               _along_pipe_motion(top, st["top_angle_deg"], A), 40.0, dt=0.1)
        steady = ts >= 24.0
        amps.append(0.5 * (T[steady].max() - T[steady].min()))
    # measured (N=20): ~16 kN and ~31 kN
    assert amps[0] > 1e3
    assert amps[1] / amps[0] == pytest.approx(2.0, rel=0.1)
