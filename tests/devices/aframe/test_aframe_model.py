"""Simplified A-frame, offshore_ocp/models/aframe.py, eqs. (10.40)-(10.42), with the idle
drum simulated by the library's own RK4 (Ocp.simulate).

With the load hanging straight below the pulley the vertical motion is an exactly linear
spring-damper-mass system (stretch is linear in z, tension linear in stretch as long as the
rope stays taut), so the analytic damped oscillator is the reference.
"""
import math

import numpy as np
import pytest

from offshore_ocp import Ocp
from offshore_ocp.devices.aframe.model import AFrameParameters, aframe_model
from offshore_ocp.motion import HarmonicSeries, VesselMotion

G = 9.81
STATES = ("load_x", "load_y", "load_z", "load_vx", "load_vy", "load_vz", "drum_angle", "drum_speed")


def reference_motion():
    """The document's test sea: surge 1 m at a 6 s period, heave 2 m at a 12 s period."""
    return VesselMotion(surge=HarmonicSeries(0.0, (1.0,), (2 * np.pi / 6,), (0.0,)),
                        heave=HarmonicSeries(0.0, (2.0,), (2 * np.pi / 12,), (0.0,)))


@pytest.fixture(scope="module")
def params():
    return AFrameParameters()


@pytest.fixture(scope="module")
def still_model(params):
    return aframe_model(params, VesselMotion())


@pytest.fixture(scope="module")
def wave_model(params):
    return aframe_model(params, reference_motion())


def test_default_parameters(params):
    assert params.pulley == (5.0, 0.0, 13.0)
    assert params.drum_centre == (-12.0, 0.0, 4.0)
    assert params.drum_radius == 1.0
    assert params.rope_EA == 5.0265e8
    assert params.rope_damping == 1.557e4
    assert params.load_mass == 1.0e5
    assert params.load_start == (5.0, 0.0, -300.0)


def test_static_quantities_by_hand(params):
    """Everything from the raw numbers, independently of the library's formulas."""
    m, EA, d = 1.0e5, 5.0265e8, 1.557e4
    HS = math.sqrt((5 - (-12)) ** 2 + 0 ** 2 + (13 - 4) ** 2)   # sqrt(370)
    SL = 13 - (-300)                                            # load straight below pulley
    L = HS + SL
    # static equilibrium: EA (L - l0) / l0 = m g
    l0 = L / (1 + m * G / EA)
    c = EA / l0
    # all of these are a few float operations: 1e-12 relative is round-off headroom
    assert params.geometric_length == pytest.approx(L, rel=1e-12)
    assert params.unstretched_length == pytest.approx(l0, rel=1e-12)
    assert params.rope_stiffness == pytest.approx(c, rel=1e-12)
    assert params.static_stretch == pytest.approx(m * G / c, rel=1e-12)
    # the stretch is also what the geometry says: rope path minus unstretched length
    assert params.static_stretch == pytest.approx(L - l0, rel=1e-9)
    assert params.natural_frequency == pytest.approx(math.sqrt(c / m), rel=1e-12)
    assert params.damping_ratio == pytest.approx(d / (2 * math.sqrt(c * m)), rel=1e-12)
    # sanity on magnitudes (a 300 m steel rope holding 100 t): ~0.65 m, ~3.9 rad/s, ~2 %
    assert 0.6 < params.static_stretch < 0.7
    assert 3.8 < params.natural_frequency < 4.0
    assert 0.015 < params.damping_ratio < 0.025


def test_model_layout(still_model, params):
    m = still_model
    assert m.x.names == STATES
    assert m.u.names == ("drum_acceleration",)
    for name in ("load_z", "rope_tension", "rope_tension_raw", "rope_stretch",
                 "rope_stiffness", "rope_speed"):
        assert name in m.output_names
    assert np.array_equal(m.x0, [5.0, 0.0, -300.0, 0, 0, 0, 0, 0])
    assert m.chains["drum_acceleration"] == ("drum_speed", "drum_angle")


def outputs_at(model, t, x, u=0.0):
    y = np.asarray(model.outputs(t, x, [u], model.param_values)).reshape(-1)
    return dict(zip(model.output_names, y))


def test_equilibrium_tension_equals_weight(still_model, params):
    y = outputs_at(still_model, 0.0, still_model.x0)
    mg = params.load_mass * G
    # tension = c (L - l0) = m g up to round-off of a ~1e6 N sum: 1e-10 relative
    assert y["rope_tension"] == pytest.approx(mg, rel=1e-10)
    assert y["rope_tension_raw"] == pytest.approx(mg, rel=1e-10)
    assert y["rope_stretch"] == pytest.approx(params.static_stretch, rel=1e-10)
    assert y["rope_stiffness"] == pytest.approx(params.rope_stiffness, rel=1e-12)
    assert y["rope_speed"] == 0.0
    # and the load's acceleration is zero there (force balance)
    xdot = np.asarray(still_model.rhs(0.0, still_model.x0, [0.0], still_model.param_values)).reshape(-1)
    assert np.abs(xdot).max() < 1e-9      # m/s^2; g = 9.81 cancels to round-off


def test_load_at_rest_stays_put(still_model):
    ocp = Ocp(still_model, horizon=10.0, intervals=100, steps_per_interval=2)
    res = ocp.simulate()
    assert res.t[0] == 0.0 and res.t[-1] == pytest.approx(10.0)
    for i, name in enumerate(STATES):
        # equilibrium is exact up to round-off; 1e-9 m (and m/s) over 10 s bounds it
        assert np.abs(res.x[name] - still_model.x0[i]).max() < 1e-9, name
    assert np.all(res.u["drum_acceleration"] == 0.0)


@pytest.fixture(scope="module")
def free_oscillation(still_model, params):
    """Ship at rest, load 0.1 m below equilibrium and released; fine step (h = 5 ms,
    omega h ~ 0.02, RK4 phase error ~ (omega h)^4 / 120 ~ 1e-9)."""
    ocp = Ocp(still_model, horizon=30.0, intervals=3000, steps_per_interval=2)
    z_eq = params.load_start[2]
    ocp.initial_state({"load_z": z_eq - 0.1})
    res = ocp.simulate()
    return res.t, res.x["load_z"] - z_eq, res


def test_natural_frequency_from_zero_crossings(free_oscillation, params):
    t, d, _ = free_oscillation
    s = np.sign(d)
    i = np.nonzero(s[:-1] * s[1:] < 0)[0]
    crossings = t[i] - d[i] * (t[i + 1] - t[i]) / (d[i + 1] - d[i])  # linear interpolation
    assert len(crossings) > 30                                      # ~18 periods in 30 s
    period = 2 * (crossings[-1] - crossings[0]) / (len(crossings) - 1)
    measured = 2 * np.pi / period
    wn, zeta = params.natural_frequency, params.damping_ratio
    wd = wn * math.sqrt(1 - zeta**2)
    # within 0.5 % ...
    assert measured == pytest.approx(wd, rel=5e-3)
    # ... and a sharper one: the linear system is integrated to ~1e-9 and zero crossings
    # of a sine are interpolated to second order, so 2e-5 holds; that separates the damped
    # frequency from the undamped one (they differ by zeta^2/2 = 2e-4)
    assert abs(measured / wd - 1) < 2e-5
    assert abs(measured / wn - 1) > 1e-4


def test_decay_per_period(free_oscillation, params):
    t, d, _ = free_oscillation
    dt = t[1] - t[0]
    k = np.nonzero((d[1:-1] > d[:-2]) & (d[1:-1] >= d[2:]) & (d[1:-1] > 0))[0] + 1
    y0, y1, y2 = d[k - 1], d[k], d[k + 1]
    offset = 0.5 * (y0 - y2) / (y0 - 2 * y1 + y2)                  # parabolic peak refinement
    peaks = y1 - 0.25 * (y0 - y2) * offset
    times = t[k] + offset * dt
    assert len(peaks) > 15
    wn, zeta = params.natural_frequency, params.damping_ratio
    Td = 2 * np.pi / (wn * math.sqrt(1 - zeta**2))
    # log-decrement from consecutive peaks (spacing Td) and from a fit over all of them
    ratio_consecutive = np.mean(peaks[1:] / peaks[:-1])
    decay_rate = -np.polyfit(times, np.log(peaks), 1)[0]
    expected_ratio = math.exp(-zeta * wn * Td)
    assert ratio_consecutive == pytest.approx(expected_ratio, rel=0.05)          # brief: 5 %
    assert math.exp(-decay_rate * Td) == pytest.approx(expected_ratio, rel=0.05)
    # the decay rate itself (what the 5 % is meant to protect): zeta omega within 1 %
    assert decay_rate == pytest.approx(zeta * wn, rel=0.01)


def test_heave_response_in_waves(wave_model, params):
    """Idle drum, reference sea, 60 s: after the start transient (decays as exp(-zeta wn t),
    ~10 % of its size by 30 s) the load follows the heave with the quasi-static gain
    1/(1 - (w/wn)^2) of the rope spring; the document says '2 m'."""
    ocp = Ocp(wave_model, horizon=60.0, intervals=600, steps_per_interval=4)
    res = ocp.simulate()
    late = res.t >= 30.0
    z = res.x["load_z"][late]
    half_p2p = (z.max() - z.min()) / 2
    assert half_p2p == pytest.approx(2.0, abs=0.1)
    w = 2 * np.pi / 12
    quasi_static = 2.0 / (1 - (w / params.natural_frequency) ** 2)
    # 2 %: the residual transient (~3 cm) and the pendulum's surge coupling are below it
    assert half_p2p == pytest.approx(quasi_static, rel=0.02)
    # the load's mean depth stays at the static one (no drift, drum idle): 5 cm
    assert abs(0.5 * (z.max() + z.min()) - params.load_start[2]) < 0.05
    assert np.all(res.x["drum_angle"] == 0.0) and np.all(res.x["drum_speed"] == 0.0)


def test_rope_only_pulls(still_model, wave_model, params):
    """tension = max(0, raw) everywhere. The waves keep the rope taut, so also release the
    load 1.5 m above equilibrium (> the 0.65 m static stretch): the rope goes slack, and
    while it is slack the load is in free fall."""
    ocp = Ocp(still_model, horizon=10.0, intervals=1000, steps_per_interval=2)
    ocp.initial_state({"load_z": params.load_start[2] + 1.5})
    slack = ocp.simulate()
    waves = Ocp(wave_model, horizon=20.0, intervals=200, steps_per_interval=4).simulate()
    for res in (slack, waves):
        S, raw = res.y["rope_tension"], res.y["rope_tension_raw"]
        assert np.all(S >= 0.0)
        assert np.array_equal(S, np.maximum(0.0, raw))   # fmax is exact, no tolerance needed
    raw = slack.y["rope_tension_raw"]
    assert np.sum(raw < 0) > 100                          # the switch was really exercised
    # free fall over RK4 steps that start and end clearly slack: dv/dt = -g exactly
    mg = params.load_mass * G
    dt = slack.t[1] - slack.t[0]
    clear = np.nonzero((raw[:-1] < -0.05 * mg) & (raw[1:] < -0.05 * mg))[0]
    assert clear.size > 50
    acc = (slack.x["load_vz"][clear + 1] - slack.x["load_vz"][clear]) / dt
    assert np.allclose(acc, -G, rtol=1e-9)   # RK4 is exact for constant acceleration


def test_rk4_fourth_order(wave_model):
    """Idle A-frame in waves, 10 s on 100 intervals with 1, 2, 4 RK4 steps each against 16
    steps: the max-over-time load_z error falls by 2^4 per halving (order in [3.5, 4.5];
    the reference's own error is 16^-4 of the coarsest, negligible)."""
    runs = {k: Ocp(wave_model, horizon=10.0, intervals=100, steps_per_interval=k).simulate()
            for k in (1, 2, 4, 16)}
    ref = runs[16].x["load_z"][::16]                      # values at the 101 interval nodes
    err = {k: np.abs(runs[k].x["load_z"][::k] - ref).max() for k in (1, 2, 4)}
    assert err[1] > 1e-5          # the coarse run is genuinely inexact (order is measurable)
    orders = [math.log2(err[1] / err[2]), math.log2(err[2] / err[4])]
    assert all(3.5 < q < 4.5 for q in orders), orders
