"""Capytaine netCDF datasets read into RAO tables (offshore_ocp/motion/rao_capytaine.py): a real
Capytaine run on a coarse box saved as Capytaine documents it, read back equal to the hull's own
table; the other complex layouts; bad files refused with the file named."""
import math

import numpy as np
import pytest

from offshore_ocp.motion import hull_bem
from offshore_ocp.motion.hull import hull_rao_table
from offshore_ocp.motion.rao_capytaine import CAPYTAINE_DOFS, dataset_coefficients, read_capytaine
from offshore_ocp.schema.hull import HullConfig

BEM = "a Capytaine run needs the [bem] extra: pip install '.[bem]'"
cpt = pytest.importorskip("capytaine", reason=BEM)
xr = pytest.importorskip("xarray", reason=BEM)
separate_complex_values = pytest.importorskip("capytaine.io.xarray", reason=BEM).separate_complex_values
rao = pytest.importorskip("capytaine.post_pro.rao", reason=BEM).rao

# the centre of gravity off the origin (x and z): the inertia and stiffness couplings are exercised
BOX = HullConfig(box={"length": 20.0, "beam": 8.0, "draft": 3.0}, centre_of_gravity=(0.5, 0.0, -0.4),
                 panel_size=2.0, omega_range_rad_s=(0.2, 1.4), n_omegas=7, heading_step_deg=45.0)
DOFS = {"influenced_dof": list(CAPYTAINE_DOFS), "radiating_dof": list(CAPYTAINE_DOFS)}


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """(hull_rao_table's table, the Capytaine dataset of that run with its RAO, as Capytaine's
    ``rao`` computes it with the same viscous roll damping)."""
    seen = []
    compute = hull_bem.hull_hydrodynamics

    def keep(*args, **kwargs):
        seen.append(compute(*args, **kwargs))
        return seen[-1]
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(hull_bem, "hull_hydrodynamics", keep)
        table = hull_rao_table(BOX, cache_dir=tmp_path_factory.mktemp("hulls"))
    ds = seen[0]
    inertia, added, _, stiffness, _ = dataset_coefficients(ds, "omega", "box")
    damping = hull_bem.viscous_roll_damping(ds["omega"].values, inertia, added, stiffness, BOX.roll_damping_ratio)
    ds["RAO"] = rao(ds, dissipation=xr.DataArray(damping, dims=tuple(DOFS), coords=DOFS))
    return table, ds


def assert_same_table(read, table, rtol=1e-9):
    """Equal to rtol of each DOF's largest value (a DOF that is zero by symmetry, sway in head seas,
    is round-off in both and not compared digit by digit)."""
    np.testing.assert_allclose(read.headings_deg, table.headings_deg, rtol=0, atol=1e-9)
    np.testing.assert_allclose(read.omegas, table.omegas, rtol=1e-12)
    scale = np.abs(table.values).max(axis=(1, 2), keepdims=True)
    assert np.all(np.abs(read.values - table.values) <= rtol * scale)


def test_a_dataset_exported_by_capytaine_reads_back_as_the_hull_table(run, tmp_path):
    table, ds = run
    path = tmp_path / "box.nc"
    cpt.export_dataset(str(path), ds)
    read, centre = read_capytaine(path)
    assert_same_table(read, table)
    assert centre == (0.0, 0.0, 0.0)
    assert read.source == str(path)


def test_the_complex_dimension_last_and_the_manual_s_own_to_netcdf(run, tmp_path):
    """The shape (..., 2) the manual describes; and ``separate_complex_values(ds).to_netcdf``."""
    table, ds = run
    last = ds.copy()
    for name in [v for v in ds.data_vars if np.iscomplexobj(ds[v])]:
        last[name] = xr.concat([ds[name].real, ds[name].imag], dim="complex").transpose(..., "complex")
    last = last.assign_coords(complex=["re", "im"])
    for i, dataset in enumerate((last, separate_complex_values(ds))):
        path = tmp_path / f"box{i}.nc"
        dataset.to_netcdf(path, encoding={"radiating_dof": {"dtype": "U"}, "influenced_dof": {"dtype": "U"}})
        assert_same_table(read_capytaine(path)[0], table)


@pytest.mark.filterwarnings("ignore:You are writing invalid netcdf features")      # what the manual does
def test_native_complex_values_with_h5netcdf(run, tmp_path):
    table, ds = run
    path = tmp_path / "box.h5.nc"
    ds.to_netcdf(path, engine="h5netcdf", invalid_netcdf=True)
    assert_same_table(read_capytaine(path)[0], table)


def test_without_a_rao_variable_it_is_solved_from_the_coefficients(run, tmp_path):
    """No viscous damping in the dataset: the table of the same hull with none."""
    _, ds = run
    path = tmp_path / "coefficients.nc"
    cpt.export_dataset(str(path), ds.drop_vars("RAO"))
    undamped = hull_bem.rao_table_of(ds, BOX.model_copy(update={"roll_damping_ratio": 0.0}))
    assert_same_table(read_capytaine(path)[0], undamped)
    fk_and_diffraction = tmp_path / "parts.nc"
    cpt.export_dataset(str(fk_and_diffraction), ds.drop_vars(["RAO", "excitation_force"]))
    assert_same_table(read_capytaine(fk_and_diffraction)[0], undamped)


def test_a_dataset_along_periods_and_its_rotation_centre(run, tmp_path):
    """Capytaine's main frequency the period (omega descending along it); the RAOs about a point
    off the origin, which the reader reports."""
    table, ds = run
    path = tmp_path / "periods.nc"
    moved = ds.swap_dims({"omega": "period"}).sortby("period")
    moved = moved.assign_coords(rotation_center=("space_coordinate", [1.0, 0.0, -2.0]))
    cpt.export_dataset(str(path), moved)
    read, centre = read_capytaine(path)
    assert_same_table(read, table)
    assert centre == (1.0, 0.0, -2.0)


def bad_rao(ds, name, fn):
    return ds.assign({name: fn(ds[name])})


BAD = {
    "not netCDF": (None, "not a netCDF dataset"),
    "no coefficients": (lambda ds: ds.drop_vars(["RAO", "added_mass"]), "no RAO variable, and no added_mass"),
    "a DOF missing": (lambda ds: ds.sel(radiating_dof=list(CAPYTAINE_DOFS[:5])), "no DOF Yaw in radiating_dof"),
    "not monotonic": (lambda ds: ds.assign_coords(omega=ds["omega"].values[[0, 2, 1, 3, 4, 5, 6]]),
                      "the frequencies are not monotonic"),
    "duplicate": (lambda ds: ds.assign_coords(omega=ds["omega"].values[[0, 1, 1, 3, 4, 5, 6]]), "comes twice"),
    "NaN": (lambda ds: bad_rao(ds, "RAO", lambda da: da.where(da["omega"] < 1.0)), "is not finite"),
    "forward speed": (lambda ds: ds.assign_coords(forward_speed=2.0), "forward speed 2 m/s"),
    "no headings": (lambda ds: ds.drop_vars(["RAO", "wave_direction"]), "no wave_direction"),
    "one heading": (lambda ds: ds.isel(wave_direction=[4]), "at least two headings"),
    "zero frequency": (lambda ds: ds.assign_coords(omega=np.r_[0.0, ds["omega"].values[1:]]), "positive and finite"),
}


@pytest.mark.parametrize("case", list(BAD))
def test_bad_datasets_are_refused_with_the_file_named(run, tmp_path, case):
    change, reason = BAD[case]
    path = tmp_path / "bad.nc"
    if change is None:
        path.write_text("heading_deg,omega_rad_s\n0,1\n")
    else:
        cpt.export_dataset(str(path), change(run[1]))
    with pytest.raises(ValueError) as err:
        read_capytaine(path)
    message = str(err.value)
    assert message.startswith(f"{path}: ") and reason in message and "\n" not in message, message


def test_a_missing_file(tmp_path):
    with pytest.raises(ValueError, match=r"missing.nc: no such Capytaine dataset$"):
        read_capytaine(tmp_path / "missing.nc")


def test_head_sea_pitch_of_a_capytaine_dataset_has_the_shipped_table_s_sign(run):
    """MSS axes: pitch bow-up positive, leading the wave by 90 deg at long waves."""
    table, _ = run
    k = table.omegas[0] ** 2 / 9.81
    pitch = table.values[4, list(table.headings_deg).index(180.0), 0] / k
    assert abs(np.angle(pitch) - math.pi / 2) < 0.1
