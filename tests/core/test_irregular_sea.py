"""Irregular seas: JONSWAP (DNV-RP-C205), RAO table, wave synthesis, irregular vessel motion."""
import csv
import math

import casadi as ca
import numpy as np
import pytest
from scipy.integrate import trapezoid

from offshore_ocp.motion import HarmonicSeries, VesselMotion
from offshore_ocp.motion import spectrum as sp
from offshore_ocp.motion.harmonic import DOF_NAMES
from offshore_ocp.motion.irregular import (
    differentiate,
    dof_kinematics,
    irregular_sea,
    irregular_vessel_motion,
    point_kinematics,
    response_std,
    series_values,
    wave_components,
)
from offshore_ocp.motion.rao import MSS_TO_PROJECT, RaoTable, default_rao_file, load_rao, long_wave_check
from offshore_ocp.motion.transforms import deck_rotation

THREE_HOURS = np.arange(0.0, 3 * 3600.0, 0.5)


@pytest.fixture(scope="module")
def table():
    return load_rao()


def _read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def _write_rows(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["heading_deg", "omega_rad_s", "dof", "amplitude", "phase_rad"])
        w.writeheader()
        w.writerows(rows)


# ---------------------------------------------------------------------- spectrum
@pytest.mark.parametrize("ratio, gamma", [(2.0, 5.0), (3.6, 5.0), (4.0, math.exp(5.75 - 4.6)),
                                          (4.5, math.exp(5.75 - 5.175)), (5.0, 1.0), (7.0, 1.0)])
def test_gamma_rule(ratio, gamma):
    hs = 4.0
    assert sp.jonswap_gamma(hs, ratio * math.sqrt(hs)) == pytest.approx(gamma, rel=1e-12)


def test_gamma_rule_is_nearly_continuous():
    hs = 2.25
    assert sp.jonswap_gamma(hs, 3.6 * 1.5 * (1 + 1e-9)) == pytest.approx(5.0, rel=1e-3)
    assert sp.jonswap_gamma(hs, 5.0 * 1.5 * (1 - 1e-9)) == pytest.approx(1.0, rel=1e-6)


@pytest.mark.parametrize("hs, tp, gamma", [(2.0, 10.0, 1.0), (2.0, 10.0, 2.0), (3.0, 9.0, 3.3),
                                           (1.0, 6.0, 5.0), (3.0, 8.0, None), (6.0, 12.0, None)])
def test_continuous_moment_gives_hs(hs, tp, gamma):
    m0 = sp.jonswap_moment(0, hs, tp, gamma)
    assert sp.significant_wave_height(m0) == pytest.approx(hs, rel=5e-3)


def test_pierson_moskowitz_is_jonswap_gamma_one_and_exact():
    w = np.linspace(0.2, 3.0, 57)
    assert np.allclose(sp.jonswap(w, 2.0, 8.0, 1.0), sp.pierson_moskowitz(w, 2.0, 8.0))
    assert sp.jonswap_moment(0, 2.0, 8.0, 1.0) == pytest.approx(2.0**2 / 16, rel=1e-9)


@pytest.mark.parametrize("gamma", [1.0, 2.0, 3.3, 5.0])
def test_spectral_periods_match_dnv_fits(gamma):
    """Tz/Tp and T1/Tp from the moments against the DNV-RP-C205 (3.5.5) polynomial fits."""
    hs, tp = 2.0, 10.0
    m0, m1, m2 = (sp.jonswap_moment(n, hs, tp, gamma) for n in range(3))
    tz_fit = 0.6673 + 0.05037 * gamma - 0.006230 * gamma**2 + 0.0003341 * gamma**3
    t1_fit = 0.7303 + 0.04936 * gamma - 0.006556 * gamma**2 + 0.0003610 * gamma**3
    assert sp.zero_upcrossing_period(m0, m2) / tp == pytest.approx(tz_fit, rel=5e-3)
    assert sp.mean_period(m0, m1) / tp == pytest.approx(t1_fit, rel=5e-3)


def test_jonswap_peak_and_refusals():
    wp = 2 * math.pi / 9.0
    w = np.linspace(0.3, 2.0, 20001)
    assert w[np.argmax(sp.jonswap(w, 3.0, 9.0, 3.3))] == pytest.approx(wp, abs=2e-3)
    with pytest.raises(ValueError, match="gamma"):
        sp.jonswap(w, 3.0, 9.0, 0.5)
    with pytest.raises(ValueError, match="hs"):
        sp.jonswap(w, -1.0, 9.0)


@pytest.mark.parametrize("s", [1.0, 5.0, 15.0, 60.0])
def test_cos2s_spreading_is_normalised(s):
    th = np.linspace(-math.pi, math.pi, 20001)
    assert trapezoid(sp.cos2s_spreading(th, s), th) == pytest.approx(1.0, rel=1e-6)
    assert sp.cos2s_quantile(0.5, s) == pytest.approx(0.0, abs=1e-9)
    assert sp.cos2s_quantile(0.25, s) == pytest.approx(-sp.cos2s_quantile(0.75, s), abs=1e-6)


# ---------------------------------------------------------------------- RAO table
def test_table_shape_and_packaged_files(table):
    assert table.values.shape == (6, 36, 36)
    assert table.headings_deg[0] == 0 and table.headings_deg[-1] == 350
    folder = default_rao_file().parent
    assert (folder / "LICENSE-MSS.txt").read_text().startswith("MIT License")
    assert "MSS" in (folder / "README.md").read_text()


def test_interpolation_returns_table_points(table):
    rows = _read_rows(default_rao_file())
    h = np.array([float(r["heading_deg"]) for r in rows])
    w = np.array([float(r["omega_rad_s"]) for r in rows])
    i = np.array([DOF_NAMES.index(r["dof"]) for r in rows])
    want = np.array([float(r["amplitude"]) * np.exp(1j * float(r["phase_rad"])) for r in rows])
    got_mss = table(w, h, frame="mss")[i, np.arange(len(rows))]
    got_project = table(w, h)[i, np.arange(len(rows))]
    assert np.allclose(got_mss, want, rtol=0, atol=1e-12)
    assert np.allclose(got_project, MSS_TO_PROJECT[i] * want, rtol=0, atol=1e-12)


def test_interpolation_linear_periodic_and_ends(table):
    w0, w1 = table.omegas[10], table.omegas[11]
    mid = table(0.5 * (w0 + w1), 120.0)
    assert np.allclose(mid, 0.5 * (table(w0, 120.0) + table(w1, 120.0)))
    # heading: periodic, 355 between 350 and 0 (=360), -10 is 350, 720 is 0
    assert np.allclose(table(w0, 355.0), 0.5 * (table(w0, 350.0) + table(w0, 0.0)))
    assert np.allclose(table(w0, -10.0), table(w0, 350.0))
    assert np.allclose(table(w0, 720.0), table(w0, 0.0))
    # frequency: hold below the first, zero above the last, table value at the last
    assert np.allclose(table(0.01, 75.0), table(table.omegas[0], 75.0))
    assert np.all(table(table.omegas[-1] * 1.01, 75.0) == 0)
    assert np.allclose(table(table.omegas[-1], 70.0), table.tabulated()[:, 7, -1])
    # broadcasting
    assert table(np.ones((4, 1)), np.zeros((1, 3))).shape == (6, 4, 3)


def test_long_wave_heave_sign(table):
    """The table's heave -> -1 (z down, MSS axes); in the project frame (z up) -> +1, phase 0."""
    report = long_wave_check(table)
    assert report["heave_z"] == "down"
    heave_head = table.dof("heave", 0.1, 180.0)
    assert abs(heave_head) == pytest.approx(1.0, abs=1e-3)
    assert abs(np.angle(heave_head)) < 1e-3
    all_headings = table.dof("heave", 0.1, np.arange(0, 360, 5.0))
    assert np.allclose(all_headings, 1.0, atol=2e-3)
    assert np.allclose(table.dof("heave", 0.1, 180.0, frame="mss"), -1.0, atol=2e-3)
    # head sea, project frame (x aft): waves travel aft, surge = particle displacement,
    # a cos(w t - pi/2); pitch (bow up positive) -> k = w^2/g with phase +pi/2
    w = table.omegas[0]
    surge = table.dof("surge", w, 180.0)
    pitch = table.dof("pitch", w, 180.0)
    assert abs(surge) == pytest.approx(1.0, abs=0.01) and np.angle(surge) == pytest.approx(-np.pi / 2, abs=0.01)
    assert abs(pitch) == pytest.approx(w**2 / 9.81, rel=0.05)
    assert np.angle(pitch) == pytest.approx(np.pi / 2, abs=0.02)


def test_user_csv_other_axes_and_half_table(table, tmp_path):
    rows = _read_rows(default_rao_file())
    # the same vessel written in x forward, y port, z up, heading counter-clockwise
    flip = {"surge": 1, "sway": -1, "heave": -1, "roll": 1, "pitch": -1, "yaw": -1}
    other = []
    for r in rows:
        phase = float(r["phase_rad"]) + (math.pi if flip[r["dof"]] < 0 else 0.0)
        other.append({**r, "heading_deg": (-float(r["heading_deg"])) % 360, "phase_rad": phase})
    _write_rows(tmp_path / "fpu.csv", other)
    loaded = RaoTable.from_csv(tmp_path / "fpu.csv", axes="fwd-port-up")
    assert np.allclose(loaded.values, table.values, atol=1e-9)
    with pytest.raises(ValueError, match="axes"):
        RaoTable.from_csv(tmp_path / "fpu.csv")            # z up read as MSS: refused
    # headings 0..180 only: completed by port/starboard symmetry
    _write_rows(tmp_path / "half.csv", [r for r in rows if float(r["heading_deg"]) <= 180])
    half = load_rao(tmp_path / "half.csv")
    assert np.allclose(half.values, table.values, rtol=0, atol=2e-6)


def test_bad_csv_is_refused(tmp_path):
    (tmp_path / "cols.csv").write_text("heading_deg,omega,dof,amplitude,phase_rad\n0,1,heave,1,0\n")
    with pytest.raises(ValueError, match="missing column"):
        RaoTable.from_csv(tmp_path / "cols.csv")
    rows = _read_rows(default_rao_file())[:-1]
    _write_rows(tmp_path / "gap.csv", rows)
    with pytest.raises(ValueError, match="full grid"):
        RaoTable.from_csv(tmp_path / "gap.csv")


# ---------------------------------------------------------------------- synthesis
@pytest.mark.parametrize("discretisation", ["perturbed", "equal_energy"])
@pytest.mark.parametrize("hs, tp, gamma", [(3.0, 9.0, 3.3), (2.0, 12.0, 1.0), (4.0, 8.0, None)])
def test_discretised_spectrum_gives_hs(hs, tp, gamma, discretisation):
    for seed in range(4):
        c = wave_components(hs, tp, seed, 200, gamma, discretisation=discretisation)
        assert len(c) == 200
        assert np.all(np.diff(c.omega) > 0)
        assert c.hs == pytest.approx(hs, rel=1e-2)
        assert 4 * math.sqrt(sp.spectral_moment(0, c.omega, c.density, c.domega)) == pytest.approx(hs, rel=1e-2)


def test_elevation_std_over_three_hours():
    sea = irregular_sea(3.0, 9.0, 180.0, seed=11)
    zeta = sea.elevation(THREE_HOURS)
    assert np.std(zeta) == pytest.approx(3.0 / 4.0, rel=0.03)
    assert abs(np.mean(zeta)) < 0.01
    assert np.allclose(sea.elevation_at(THREE_HOURS[:200]), zeta[:200])


@pytest.mark.parametrize("hs, tp, heading, spreading", [(3.0, 9.0, 180.0, None), (2.0, 7.0, 180.0, None),
                                                        (2.5, 10.0, 135.0, 8.0)])
def test_heave_std_matches_spectrum(hs, tp, heading, spreading):
    sea = irregular_sea(hs, tp, heading, seed=5, spreading_s=spreading)
    heave = sea.motion.heave(THREE_HOURS)
    c = sea.components
    rao_heave = sea.rao.dof("heave", c.omega, c.heading_deg)
    # sqrt(sum |RAO(w_j)|^2 S(w_j) dw) with S at the component frequencies ...
    point = math.sqrt(np.sum(np.abs(rao_heave) ** 2 * sp.jonswap(c.omega, hs, tp) * c.domega))
    # ... and with the cell-mean S the components carry (a^2 / 2 = S dw)
    cells = math.sqrt(np.sum(np.abs(rao_heave) ** 2 * c.density * c.domega))
    assert cells == pytest.approx(sea.dof_std("heave"), rel=1e-9)
    assert np.std(heave) == pytest.approx(point, rel=0.03)
    assert np.std(heave) == pytest.approx(cells, rel=0.03)
    if spreading is None:      # and the continuous spectrum
        assert np.std(heave) == pytest.approx(response_std("heave", hs, tp, heading), rel=0.03)


def test_roll_std_beam_sea():
    sea = irregular_sea(2.0, 9.0, 90.0, seed=3)
    roll = sea.motion.roll(THREE_HOURS)
    assert np.std(roll) == pytest.approx(sea.dof_std("roll"), rel=0.03)
    assert np.std(roll) == pytest.approx(sea.dof_std_continuous("roll"), rel=0.03)


def test_seed_reproducibility():
    a = irregular_vessel_motion(3.0, 9.0, 180.0, seed=42)
    b = irregular_vessel_motion(3.0, 9.0, 180.0, seed=42)
    c = irregular_vessel_motion(3.0, 9.0, 180.0, seed=43)
    assert isinstance(a, VesselMotion) and isinstance(a.heave, HarmonicSeries)
    assert a == b
    assert a != c
    t = np.linspace(0, 60, 121)
    assert np.array_equal(a.heave(t), b.heave(t))
    assert np.max(np.abs(a.heave(t) - c.heave(t))) > 0.1
    g = irregular_vessel_motion(3.0, 9.0, 180.0, seed=np.random.default_rng(42))
    assert g == a


def test_components_and_phases():
    sea = irregular_sea(3.0, 9.0, 180.0, seed=1, n_components=250)
    assert all(len(getattr(sea.motion, n).amplitudes) <= 250 for n in DOF_NAMES)
    assert len(sea.motion.heave.amplitudes) > 200          # only components above the table drop
    # sine form: a cos(w t + e) == a sin(w t + e + pi/2)
    c = sea.components
    t = np.linspace(0, 30, 61)
    direct = np.sum(c.amplitude[:, None] * np.cos(np.outer(c.omega, t) + c.phase[:, None]), axis=0)
    assert np.allclose(sea.elevation(t), direct)
    h = sea.rao_values[2]
    heave = np.sum((c.amplitude * np.abs(h))[:, None]
                   * np.cos(np.outer(c.omega, t) + (np.angle(h) + c.phase)[:, None]), axis=0)
    assert np.allclose(sea.motion.heave(t), heave)


# ---------------------------------------------------------------------- kinematics
def test_series_derivatives_exact():
    sea = irregular_sea(3.0, 9.0, 160.0, seed=2)
    t = np.linspace(0, 50, 101)
    dt = 1e-4
    for name in ("heave", "pitch"):
        s = getattr(sea.motion, name)
        fd1 = (s(t + dt) - s(t - dt)) / (2 * dt)
        fd2 = (s(t + dt) - 2 * s(t) + s(t - dt)) / dt**2
        assert np.allclose(series_values(s, t, 1), fd1, atol=1e-7)
        assert np.allclose(series_values(s, t, 2), fd2, atol=1e-4)
        assert np.allclose(differentiate(s, 1)(t), series_values(s, t, 1))


def test_point_kinematics_against_casadi_and_rotation():
    sea = irregular_sea(3.0, 9.0, 150.0, seed=7, spreading_s=10.0)
    motion, p = sea.motion, [12.0, -3.0, 15.0]
    t = ca.SX.sym("t")
    r = motion.point(t, p)
    v = motion.point_velocity(t, p)
    a = ca.jacobian(v, t)
    f = ca.Function("f", [t], [r, v, a])
    tt = np.linspace(0.0, 120.0, 13)
    rn, vn, an = point_kinematics(motion, tt, p)
    for k, ti in enumerate(tt):
        rs, vs, acc = (np.array(x).ravel() for x in f(ti))
        assert np.allclose(rs, rn[k], atol=1e-10)
        assert np.allclose(vs, vn[k], atol=1e-10)
        assert np.allclose(acc, an[k], atol=1e-10)
    q, _, _ = dof_kinematics(motion, tt)
    rot = np.array(deck_rotation(*q[3:, 4]))
    assert np.allclose(rn[4], q[:3, 4] + rot @ np.array(p))
    # MX works as well
    tm = ca.MX.sym("t")
    g = ca.Function("g", [tm], [motion.point(tm, p)])
    assert np.allclose(np.array(g(tt[3])).ravel(), rn[3])
