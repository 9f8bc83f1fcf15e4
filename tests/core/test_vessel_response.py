"""Spectral motions of the vessel and its deck points against two other ways of computing them:
the continuous response std of motion/irregular.py, and a time series of the same sea."""
import math

import numpy as np
import pytest

from offshore_ocp.analysis.vessel_response import VesselView, sea_statistics, table_summary
from offshore_ocp.motion.irregular import default_omega_range, irregular_sea, point_kinematics, response_std
from offshore_ocp.motion.rao import load_rao, point_rao
from offshore_ocp.motion.spectrum import spreading_directions
from offshore_ocp.schema.common import SeaStateConfig

PULLEY = (38.0, 0.0, 13.0)           # 38 m aft of the origin, 13 m up (problems/aframe_mpc.yaml)


def view(heading=180.0, spreading=None, swell=None):
    sea = SeaStateConfig(hs=2.5, tp=9.0, heading_deg=heading, seed=1, spreading_s=spreading, swell=swell)
    return VesselView(load_rao(), sea, {"pulley": PULLEY})


@pytest.mark.parametrize("heading, spreading", [(180.0, None), (150.0, None), (120.0, 6.0)])
def test_dof_amplitudes_are_twice_the_continuous_response_std(heading, spreading):
    stats = sea_statistics(view(heading, spreading))
    for dof in ("surge", "heave", "roll", "pitch"):
        std = response_std(dof, 2.5, 9.0, heading, spreading_s=spreading)
        assert stats["dofs"][dof]["significant_amplitude"] == pytest.approx(2 * std, rel=5e-3), dof


@pytest.mark.parametrize("heading, spreading", [(180.0, None), (120.0, 6.0), (90.0, 2.0)])
def test_ocp_vessel_and_the_continuous_std_compute_one_sea_one_way(heading, spreading):
    """On the same frequencies the two integrate the spreading by one quadrature: equal to the
    last bit."""
    omega = np.linspace(*default_omega_range(9.0), 4001)
    stats = sea_statistics(view(heading, spreading), omega)
    for dof in ("surge", "sway", "heave", "roll", "pitch", "yaw"):
        std = response_std(dof, 2.5, 9.0, heading, spreading_s=spreading)
        assert stats["dofs"][dof]["significant_amplitude"] == 2 * std, dof


def test_the_spreading_quadrature_integrates_the_cos2s_moments():
    """sum w = 1, and the mean of cos(theta) is the analytic s / (s + 1)."""
    th, w = spreading_directions(6.0)
    assert w.sum() == pytest.approx(1.0, abs=1e-14)
    assert float(w @ np.cos(th)) == pytest.approx(6.0 / 7.0, rel=1e-9)
    assert spreading_directions(None)[0].tolist() == [0.0]


def test_a_swell_adds_its_variance():
    swell = {"hs": 1.5, "tp": 14.0, "heading_deg": 120.0}
    both = sea_statistics(view(swell=swell))["dofs"]["heave"]["significant_amplitude"]
    wind = 2 * response_std("heave", 2.5, 9.0, 180.0)
    alone = 2 * response_std("heave", 1.5, 14.0, 120.0)
    assert both == pytest.approx(math.hypot(wind, alone), rel=5e-3)


def _upcrossing_period(y, dt):
    y = y - y.mean()
    crossings = np.count_nonzero((y[:-1] < 0) & (y[1:] >= 0))
    return dt * (y.size - 1) / crossings


@pytest.mark.slow
def test_pulley_motion_agrees_with_a_time_series_of_the_same_sea():
    """An hour of the pulley (exact rotations of (10.41)) in a 1000-component sea: its std
    and mean upcrossing period against the spectral 2 sqrt(m0) / 2 and 2 pi sqrt(m0/m2). The sea
    has deterministic amplitudes, so the time std converges to the discrete spectrum's: 3 %
    covers the discretisation of the sea; the period counts crossings of a random series."""
    sea = irregular_sea(2.5, 9.0, 150.0, 7, n_components=1000)
    dt = 0.25
    t = np.arange(0.0, 3600.0, dt)
    position = np.concatenate([point_kinematics(sea.motion, part, PULLEY)[0] for part in np.array_split(t, 20)])
    stats = sea_statistics(view(150.0))["points"]["pulley"]
    for k, axis in enumerate("xyz"):
        y = position[:, k] - PULLEY[k]
        assert 2 * y.std() == pytest.approx(stats[axis]["significant_amplitude"], rel=0.03), axis
        assert _upcrossing_period(y, dt) == pytest.approx(stats[axis]["zero_crossing_period_s"], rel=0.05), axis


def test_point_rao_is_translation_plus_rotation_cross_r():
    """Project frame (x aft, z up): a point aft of the origin goes up as the bow goes down
    (pitch positive about y starboard lifts the stern: z = heave - x pitch for x aft)."""
    h = np.zeros((6, 1), dtype=complex)
    h[4] = 0.01                                         # pitch 0.01 rad
    moved = point_rao(h, (10.0, 0.0, 0.0))
    assert moved[2, 0] == pytest.approx(-0.1)
    h = np.zeros((6, 1), dtype=complex)
    h[3] = 0.01                                         # roll about x aft
    moved = point_rao(h, (0.0, 0.0, 5.0))
    assert moved[1, 0] == pytest.approx(-0.05) and moved[2, 0] == 0


def test_the_point_kinematics_agree_with_point_rao_on_one_wave():
    """One small wave: the time series of (10.41)'s exact kinematics has the amplitude of |point_rao|."""
    sea = irregular_sea(0.01, 9.0, 150.0, 3, n_components=200)
    t = np.linspace(0.0, 400.0, 4001)
    z = point_kinematics(sea.motion, t, PULLEY)[0][:, 2] - PULLEY[2]
    components = sea.components
    h = load_rao()(components.omega, 150.0, "project")
    zr = point_rao(h, PULLEY)[2]
    series = sum(a * abs(r) * np.cos(w * t + np.angle(r) + e)
                 for a, w, e, r in zip(components.amplitude, components.omega, components.phase, zr))
    assert np.abs(z - series).max() <= 1e-3 * np.abs(series).max()


def test_table_summary_names_the_roll_peak_at_beam_seas():
    peaks = table_summary(load_rao())["peaks"]
    assert peaks["roll"]["heading_deg"] in (80.0, 90.0, 100.0, 260.0, 270.0, 280.0)
    assert peaks["heave"]["max_amplitude"] > 1.0


def test_the_figure_draws_the_unexcited_dofs_as_zero_and_names_the_shipped_table():
    """Head seas excite no sway, roll or yaw (rounding noise, about 1e-14 of the heave);
    bow-quartering seas excite all six."""
    from offshore_ocp.analysis.vessel_plot import noise_dofs, table_name
    from offshore_ocp.analysis.vessel_response import omega_grid, response_spectra
    for heading, expected in ((180.0, [False, True, False, True, False, True]), (150.0, [False] * 6)):
        v = view(heading)
        dofs = response_spectra(v, omega_grid(v))[1]
        assert noise_dofs(dofs).tolist() == expected, heading
    assert table_name(load_rao()) == "the shipped table (MSS supply vessel)"
