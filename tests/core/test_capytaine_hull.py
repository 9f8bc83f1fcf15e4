"""RAOs of a hull computed with Capytaine (offshore_ocp/motion/hull.py, hull_bem.py, hull_cache.py):
the long-wave limits that pin Capytaine's conventions, the heave and roll resonances of a box
where the textbook puts them, the disk cache, the errors.

One BEM run of a coarse box barge (232 panels, 61 frequencies, 5 headings) serves the physics
tests; the cache tests run a box at 2 frequencies."""
import importlib.metadata
import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

from offshore_ocp.motion import hull_bem, hull_cache
from offshore_ocp.motion.hull import hull_rao_table
from offshore_ocp.motion.hull_periods import matrix_about, natural_frequency, refined_peak
from offshore_ocp.motion.rao import MSS_TO_PROJECT, long_wave_check
from offshore_ocp.schema.hull import HullConfig

G, RHO = 9.81, 1025.0
L, B, T, ZG = 30.0, 10.0, 3.0, -0.5
BARGE = HullConfig(box={"length": L, "beam": B, "draft": T}, centre_of_gravity=(0.0, 0.0, ZG), panel_size=2.0,
                   omega_range_rad_s=(0.1, 1.6), n_omegas=61, heading_step_deg=45.0, water_density=RHO)
TINY = HullConfig(box={"length": 12.0, "beam": 6.0, "draft": 2.0}, panel_size=2.0, omega_range_rad_s=(0.3, 1.0),
                  n_omegas=2, heading_step_deg=90.0)
HEAVE, ROLL, PITCH, SWAY, SURGE = 2, 3, 4, 1, 0


@pytest.fixture(scope="module")
def bem():
    """Capytaine (and the mesh reader), or the test is skipped: they are the [bem] extra."""
    pytest.importorskip("meshio", reason="a hull's BEM run needs the [bem] extra: pip install '.[bem]'")
    return pytest.importorskip("capytaine", reason="a hull's BEM run needs the [bem] extra: pip install '.[bem]'")


@pytest.fixture(scope="module")
def barge(bem, tmp_path_factory):
    """(table from hull_rao_table, the Capytaine dataset of that same run)."""
    seen = []
    compute = hull_bem.hull_hydrodynamics

    def keep(*args, **kwargs):
        seen.append(compute(*args, **kwargs))
        return seen[-1]
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(hull_bem, "hull_hydrodynamics", keep)
        table = hull_rao_table(BARGE, cache_dir=tmp_path_factory.mktemp("hulls"))
    return table, seen[0]


def heading(table, beta):
    return list(table.headings_deg).index(beta)


def test_long_waves_heave_follows_the_surface_and_pitch_leads_by_90_degrees(barge):
    table, _ = barge
    check = long_wave_check(table)
    assert check["heave_z"] == "down"                        # MSS z down: -1, phase pi
    project = table.tabulated("project")[HEAVE, :, 0]
    np.testing.assert_allclose(project, 1.0, atol=1e-3)     # project z up: +1, phase 0
    k = table.omegas[0] ** 2 / G
    # head sea, bow-up positive (MSS): the shipped table's +90 deg lead, slope k
    assert abs(table.values[PITCH, heading(table, 180.0), 0] / k - 1j) < 0.02
    # head sea surge: the particles' orbit, +90 deg; waves travelling to starboard: sway lags 90 deg
    assert abs(table.values[SURGE, heading(table, 180.0), 0] - 1j) < 0.02
    assert abs(table.values[SWAY, heading(table, 90.0), 0] + 1j) < 0.02


@pytest.mark.slow          # the barge's BEM run (seconds), shared
def test_beam_sea_from_port_comes_from_the_mirror_with_the_right_roll_sign(barge):
    """Capytaine computed waves travelling to port (MSS 180..360); MSS 90 is mirrored from 270.
    Waves travelling to starboard lift the starboard side first: roll (starboard down +) leads."""
    table, _ = barge
    k = table.omegas[0] ** 2 / G
    assert abs(table.values[ROLL, heading(table, 90.0), 0] / k - 1j) < 0.1          # + 90 deg, the slope
    np.testing.assert_allclose(table.values[:, heading(table, 270.0)],
                               table.values[:, heading(table, 90.0)] * np.array([1, -1, 1, -1, 1, -1])[:, None])


@pytest.mark.slow          # the barge's BEM run (seconds), shared
def test_hydrostatics_and_inertia_about_the_origin(barge):
    _, ds = barge
    c = ds["hydrostatic_stiffness"].values
    m = RHO * L * B * T
    gm = T / 2 + B**2 / (12 * T) - (T + ZG)
    assert c[2, 2] == pytest.approx(RHO * G * L * B, rel=1e-9)
    assert c[3, 3] == pytest.approx(RHO * G * L * B * T * gm, rel=1e-9)      # the Gauss points: exact for a box
    inertia = ds["inertia_matrix"].values
    kxx = 0.35 * B
    assert inertia[0, 0] == pytest.approx(m, rel=1e-9)
    assert inertia[3, 3] == pytest.approx(m * (kxx**2 + ZG**2), rel=1e-9)
    assert inertia[1, 3] == pytest.approx(-m * ZG, rel=1e-9) and inertia[0, 4] == pytest.approx(m * ZG, rel=1e-9)
    np.testing.assert_allclose(inertia, inertia.T)


# ---- resonances ------------------------------------------------------------------------
@pytest.mark.slow          # the barge's BEM run (seconds), shared
def test_heave_natural_period_of_a_box(barge):
    """Computed: the peak of |heave RAO| in beam seas (refined by a parabola), and the zero of the
    real part of the heave dynamic stiffness F3 / X3 (the table's heave, the run's excitation:
    heave is uncoupled in beam seas). Analytic: 2 pi sqrt((m + a33) / (rho g A_wp)), a33 of the run
    at that frequency."""
    table, ds = barge
    omegas = table.omegas
    a33 = ds["added_mass"].sel(influenced_dof="Heave", radiating_dof="Heave").values
    analytic = 2 * math.pi / natural_frequency(omegas, a33, RHO * G * L * B, RHO * L * B * T)
    beam = table.values[HEAVE, heading(table, 90.0)]
    assert 2 * math.pi / refined_peak(omegas, np.abs(beam)) == pytest.approx(analytic, rel=0.05)
    heave_cpt = np.conj(beam * MSS_TO_PROJECT[HEAVE])            # back to Capytaine's z up, exp(-i w t)
    force = ds["excitation_force"].sel(influenced_dof="Heave").sel(wave_direction=math.pi / 2, method="nearest")
    stiffness = (force.values / heave_cpt).real      # MSS 90 = Capytaine 270 deg, heave the same as at 90
    k = int(np.flatnonzero((stiffness[:-1] > 0) & (stiffness[1:] <= 0))[0])
    crossing = omegas[k] + (omegas[k + 1] - omegas[k]) * stiffness[k] / (stiffness[k] - stiffness[k + 1])
    assert 2 * math.pi / crossing == pytest.approx(analytic, rel=0.05)


@pytest.mark.slow          # the barge's BEM run (seconds), shared
def test_roll_resonance_where_the_metacentric_height_puts_it(barge):
    """GM = KB + BM - KG, T = 2 pi sqrt((I44 + A44) / (rho g V GM)), I44 and A44 about the centre
    of gravity; the computed one: the peak of |roll RAO| in beam seas. Within 5 %: the formula
    leaves out the sway-roll coupling (A24^2 / (m + A22) against I44 + A44) and the shift of the
    peak by the damping (5 % of critical and the radiation damping), both small for this box."""
    table, ds = barge
    omegas = table.omegas
    m, volume = RHO * L * B * T, L * B * T
    gm = T / 2 + B**2 / (12 * T) - (T + ZG)
    added = ds["added_mass"].sel(influenced_dof=list(hull_bem.CAPYTAINE_DOFS),
                                 radiating_dof=list(hull_bem.CAPYTAINE_DOFS)).values
    a44 = np.array([matrix_about(a, (0.0, 0.0, ZG))[3, 3] for a in added])
    analytic = 2 * math.pi / natural_frequency(omegas, a44, RHO * G * volume * gm, m * (0.35 * B) ** 2)
    computed = 2 * math.pi / refined_peak(omegas, np.abs(table.values[ROLL, heading(table, 90.0)]))
    assert computed == pytest.approx(analytic, rel=0.05)


def test_viscous_roll_damping_is_the_fraction_of_critical():
    omegas = np.linspace(0.2, 2.0, 10)
    inertia, stiffness = np.diag([1e6, 1e6, 1e6, 4e7, 9e8, 9e8]), np.diag([0, 0, 3e6, 1e7, 1e9, 0])
    added = np.broadcast_to(np.diag([1e5, 2e5, 5e5, 1e7, 1e8, 1e8]), (10, 6, 6))
    damping = hull_bem.viscous_roll_damping(omegas, inertia, added, stiffness, 0.05)
    assert damping[3, 3] == pytest.approx(2 * 0.05 * math.sqrt(5e7 * 1e7))
    assert np.count_nonzero(damping) == 1
    with pytest.raises(ValueError, match="unstable in roll"):
        hull_bem.viscous_roll_damping(omegas, inertia, added, -stiffness, 0.05)


# ---- the cache -------------------------------------------------------------------------
@pytest.fixture
def bem_calls(bem, monkeypatch):
    calls = []
    solve = hull_bem.solve_problems
    monkeypatch.setattr(hull_bem, "solve_problems", lambda *a, **k: calls.append(1) or solve(*a, **k))
    return calls


def test_the_cache_returns_the_same_table_without_a_bem_run(tmp_path, bem_calls):
    first = hull_rao_table(TINY, cache_dir=tmp_path)
    second = hull_rao_table(TINY, cache_dir=tmp_path)
    assert len(bem_calls) == 1
    assert [p.suffix for p in tmp_path.iterdir()] == [".npz"]
    np.testing.assert_array_equal(second.values, first.values)
    np.testing.assert_array_equal(second.omegas, first.omegas)
    np.testing.assert_array_equal(second.headings_deg, first.headings_deg)
    assert second.source == first.source
    assert first.source.startswith(f"hull box 12 x 6 x 2 m (Capytaine {importlib.metadata.version('capytaine')}, ")


@pytest.mark.parametrize("damage", ["truncate", "garbage", "other key"])
def test_a_damaged_entry_is_computed_again(tmp_path, bem_calls, damage):
    table = hull_rao_table(TINY, cache_dir=tmp_path)
    entry = tmp_path / f"{hull_cache.hull_key(TINY)}.npz"
    if damage == "truncate":
        entry.write_bytes(entry.read_bytes()[:200])
    elif damage == "garbage":
        data = bytearray(entry.read_bytes())
        data[300:340] = b"\xff" * 40
        entry.write_bytes(bytes(data))
    else:
        hull_cache.store_table(entry, "0" * 64, table)
    again = hull_rao_table(TINY, cache_dir=tmp_path)
    assert len(bem_calls) == 2
    np.testing.assert_array_equal(again.values, table.values)
    assert hull_cache.load_table(entry, hull_cache.hull_key(TINY)) is not None     # written back


def test_an_unwritable_cache_computes_without_caching(tmp_path, bem_calls):
    blocker = tmp_path / "a file"
    blocker.write_text("")
    hull_rao_table(TINY, cache_dir=blocker / "hulls")
    hull_rao_table(TINY, cache_dir=blocker / "hulls")
    assert len(bem_calls) == 2


def test_the_key_follows_the_inputs(bem, tmp_path, monkeypatch):
    key = hull_cache.hull_key(TINY)
    assert hull_cache.hull_key(TINY.model_copy(update={"roll_damping_ratio": 0.1})) != key
    assert hull_cache.hull_key(HullConfig.model_validate(json.loads(TINY.model_dump_json()))) == key
    mesh = tmp_path / "hull.gdf"
    mesh.write_text("one")
    with_mesh = HullConfig(mesh=str(mesh))
    before = hull_cache.hull_key(with_mesh)
    mesh.write_text("two")
    assert hull_cache.hull_key(with_mesh) != before
    monkeypatch.setattr(hull_cache, "capytaine_version", lambda: "0.0")
    assert hull_cache.hull_key(TINY) != key


def test_the_cache_folder(monkeypatch, tmp_path):
    monkeypatch.setenv("OFFSHORE_OCP_CACHE", str(tmp_path / "c"))
    assert hull_cache.hulls_folder() == tmp_path / "c" / "hulls"
    monkeypatch.delenv("OFFSHORE_OCP_CACHE")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "x"))
    assert hull_cache.hulls_folder() == tmp_path / "x" / "offshore_ocp" / "hulls"
    monkeypatch.delenv("XDG_CACHE_HOME")
    monkeypatch.setenv("HOME", str(tmp_path / "h"))
    assert hull_cache.hulls_folder() == tmp_path / "h" / ".cache" / "offshore_ocp" / "hulls"


# ---- errors, imports, silence -----------------------------------------------------------
def test_without_capytaine(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "capytaine", None)          # import capytaine raises ImportError
    with pytest.raises(ValueError) as err:
        hull_rao_table(TINY, cache_dir=tmp_path)
    assert str(err.value) == "hull: needs Capytaine, install it with pip install '.[bem]'"

    def absent(name):
        raise importlib.metadata.PackageNotFoundError(name)
    monkeypatch.setattr(hull_cache.metadata, "version", absent)
    with pytest.raises(ValueError, match=r"^hull: needs Capytaine"):
        hull_cache.hull_key(TINY)


def write_gdf(path, faces):
    """A WAMIT .gdf mesh of the quadrilaterals ``faces`` (n, 4, 3)."""
    lines = ["box", "1.0 9.81", "0 0", str(len(faces))]
    lines += [" ".join(f"{c:.9g}" for c in vertex) for face in faces for vertex in face]
    path.write_text("\n".join(lines) + "\n")


def box_faces(length, beam, height, top):
    """The closed box's panels (2 m), from z = top - height to top, normals out."""
    import capytaine as cpt
    mesh = cpt.mesh_parallelepiped(size=(length, beam, height), center=(0, 0, top - height / 2),
                                   resolution=(6, 3, 2))
    return np.asarray(mesh.vertices)[np.asarray(mesh.faces)]


def test_a_mesh_file_is_clipped_at_the_waterline(bem, tmp_path):
    """The whole hull, 1 m of freeboard: its wetted part has the box's hydrostatics and inertia."""
    path = tmp_path / "hull.gdf"
    write_gdf(path, box_faces(12.0, 6.0, 3.0, top=1.0))
    hull = HullConfig(mesh=str(path), omega_range_rad_s=(0.3, 1.0), n_omegas=2, heading_step_deg=90.0)
    ds = hull_bem.hull_hydrodynamics(hull)
    box = hull_bem.rigid_body_inertia(1025.0 * 12 * 6 * 2, (0, 0, 0), (0.35 * 6, 0.25 * 12, 0.25 * 12))
    np.testing.assert_allclose(ds["inertia_matrix"].values, box, rtol=1e-9)
    assert ds["hydrostatic_stiffness"].values[2, 2] == pytest.approx(1025.0 * G * 12 * 6, rel=1e-9)
    assert ds.sizes["wave_direction"] == 3                      # symmetric: 0, 90, 180, mirrored
    assert abs(hull_bem.rao_table_of(ds, hull).tabulated("project")[HEAVE, :, 0] - 1).max() < 0.05


def write_stl(path, faces):
    """An ASCII STL of the quadrilaterals ``faces``, each split into two triangles."""
    lines = ["solid hull"]
    for a, b, c, d in faces:
        for tri in ((a, b, c), (a, c, d)):
            normal = np.cross(tri[1] - tri[0], tri[2] - tri[0])
            lines += [f"facet normal {' '.join(f'{v:.9g}' for v in normal / np.linalg.norm(normal))}",
                      "outer loop", *(f"vertex {' '.join(f'{v:.9g}' for v in p)}" for p in tri),
                      "endloop", "endfacet"]
    path.write_text("\n".join(lines + ["endsolid hull"]) + "\n")


def test_an_stl_mesh_has_the_same_hydrostatics_as_the_box_it_describes(bem, tmp_path):
    """CAD hulls come as STL (read through meshio): triangles of the box with 1 m freeboard."""
    path = tmp_path / "hull.stl"
    write_stl(path, box_faces(12.0, 6.0, 3.0, top=1.0))
    hull = HullConfig(mesh=str(path), omega_range_rad_s=(0.3, 1.0), n_omegas=2, heading_step_deg=90.0)
    ds = hull_bem.hull_hydrodynamics(hull)
    assert ds["hydrostatic_stiffness"].values[2, 2] == pytest.approx(1025.0 * G * 12 * 6, rel=1e-9)
    assert ds["inertia_matrix"].values[0, 0] == pytest.approx(1025.0 * 12 * 6 * 2, rel=1e-9)
    assert abs(hull_bem.rao_table_of(ds, hull).tabulated("project")[HEAVE, :, 0] - 1).max() < 0.05


def test_an_asymmetric_hull_is_computed_all_round(bem):
    hull = TINY.model_copy(update={"centre_of_gravity": (0.0, 0.5, 0.0), "roll_damping_ratio": 0.0})
    table = hull_bem.hull_rao(hull)
    np.testing.assert_array_equal(table.headings_deg, [0.0, 90.0, 180.0, 270.0])


@pytest.mark.parametrize("name, content, reason", [
    ("hull.gdf", "not a mesh\n", "cannot be read as a mesh"),
    ("hull.stl", "solid nothing\n", "cannot be read as a mesh"),
    ("hull.gdf", None, "no wetted part"),
])
def test_mesh_errors_name_the_file(bem, tmp_path, name, content, reason):
    path = tmp_path / name
    if content is None:
        write_gdf(path, box_faces(12.0, 6.0, 3.0, top=4.0))      # all above the waterline
    else:
        path.write_text(content)
    with pytest.raises(ValueError) as err:
        hull_rao_table(HullConfig(mesh=str(path), n_omegas=2), cache_dir=tmp_path)
    assert str(err.value).startswith(f"hull.mesh: {path}: {reason}") and "\n" not in str(err.value)
    with pytest.raises(ValueError, match=r"^hull.mesh: .*missing.gdf: no such mesh file"):
        hull_rao_table(HullConfig(mesh=str(tmp_path / "missing.gdf")), cache_dir=tmp_path)


def test_a_fifo_as_mesh_is_refused_without_being_opened(tmp_path):
    os.mkfifo(tmp_path / "hull.gdf")
    with pytest.raises(ValueError, match=r"^hull.mesh: .*hull.gdf: a FIFO \(named pipe\), not a regular file"):
        hull_rao_table(HullConfig(mesh=str(tmp_path / "hull.gdf"), n_omegas=2), cache_dir=tmp_path)


@pytest.mark.slow
def test_importing_needs_no_capytaine_and_computing_prints_nothing(bem, tmp_path):
    """In a fresh process (Capytaine's import and its first tabulation warn otherwise)."""
    code = f"""
import logging, sys
import offshore_ocp, offshore_ocp.motion.hull, offshore_ocp.motion.rao_capytaine
assert "capytaine" not in sys.modules
from offshore_ocp.motion.hull import hull_rao_table
from offshore_ocp.schema.hull import HullConfig
hull_rao_table(HullConfig.model_validate_json({TINY.model_dump_json()!r}), cache_dir={str(tmp_path)!r})
assert "capytaine" in sys.modules and logging.getLogger().handlers == []
"""
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert (done.stdout, done.stderr) == ("", "")
