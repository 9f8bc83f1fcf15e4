"""Capytaine results: a netCDF dataset read into a :class:`~.rao.RaoTable`, and the equation of
motion that turns Capytaine's hydrodynamic coefficients into motion RAOs.

Capytaine's conventions, converted here (checked on a computed box, ``tests/core/
test_capytaine_hull.py``: the long-wave heave tends to +1 and the head-sea pitch to ``1j * k``,
k = w^2 / g, in Capytaine's own form):

- time dependence exp(-i w t): a motion Re(X e^{-i w t}) for the wave elevation
  Re(e^{-i w t}) = cos(w t) at the origin. In the form a |RAO| cos(w t + arg RAO + e) of
  :mod:`.rao` that is ``RAO = conj(X)``; the head-sea pitch ``conj(1j k)`` lags the wave by 90
  deg, bow down first (y port), which is the shipped table's +90 deg lead once bow-up positive;
- axes: the mesh's, x forward, y port, z up (the hull frame), ``wave_direction`` the direction
  the waves travel to, counter-clockwise from +x, in radians (pi: head sea): the signs
  :data:`~.rao.FWD_PORT_UP_TO_MSS` and beta_MSS = -wave_direction;
- DOFs Surge, Sway, Heave, Roll, Pitch, Yaw (m and rad per m of wave amplitude), the rotations
  about the dataset's ``rotation_center``.

A dataset as Capytaine saves it (``cpt.export_dataset``) holds each complex array as a real one
with a ``complex`` dimension labelled ``re``, ``im`` (first in the arrays Capytaine writes, last
in the shape its manual describes: both are read); a file written with h5netcdf's
``invalid_netcdf=True`` holds complex arrays as they are. The motion RAO is the ``RAO`` variable
(``ds["RAO"] = cpt.post_pro.rao(ds)``) if there is one, else solved here from the added mass,
radiation damping, excitation force, hydrostatic stiffness and inertia matrix, without any
damping the dataset does not hold.
"""
import math
from pathlib import Path

import numpy as np

from .rao import table_from_records

#: Capytaine's names of the rigid-body DOFs, in the order of :data:`~.harmonic.DOF_NAMES`.
CAPYTAINE_DOFS = ("Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw")
DOF_DIMS = ("radiating_dof", "influenced_dof")
MATRICES = ("added_mass", "radiation_damping", "hydrostatic_stiffness", "inertia_matrix")


def read_capytaine(path):
    """(table in MSS axes about the dataset's rotation centre, that centre (x fwd, y port, z up,
    m) or None) of a Capytaine netCDF dataset."""
    path = Path(path)
    ds = merge_complex(_open(path), path)
    _check_zero_speed(ds, path)
    fdim = _frequency_dim(ds, path)
    if "wave_direction" not in ds.coords:
        raise ValueError(f"{path}: no wave_direction: not a dataset of diffraction results")
    ds = ds if "wave_direction" in ds.dims else ds.expand_dims("wave_direction")
    rao = _rao_variable(ds)
    if rao is not None:
        values = _array(ds[rao], (fdim, "wave_direction", _dof_dim(ds[rao], rao, path)), rao, path)
    else:
        values = equation_of_motion(ds["omega"].values, *dataset_coefficients(ds, fdim, path))
    omegas, values = _ascending(ds["omega"].values, values, path)
    _check_finite(values, omegas, ds["wave_direction"].values, path)
    table = capytaine_table(values, omegas, ds["wave_direction"].values, path)
    return table, rotation_center(ds, path)


def capytaine_table(rao, omegas, wave_direction_rad, source):
    """The :class:`RaoTable` (MSS axes, the project's phase) of RAOs in Capytaine's form,
    ``rao[k, h, i]`` at ``omegas[k]``, ``wave_direction_rad[h]``, DOF i of :data:`CAPYTAINE_DOFS`;
    a 0..180 deg table is mirrored to 360. ``source`` names it in the table and in errors."""
    headings = np.round(np.degrees(np.asarray(wave_direction_rad, dtype=float)) % 360.0, 9) % 360.0
    if np.unique(headings).size != headings.size:
        raise ValueError(f"{source}: a wave direction comes twice (modulo 360 deg)")
    project = np.conj(rao)                 # exp(-i w t) -> the lead of a cos(w t + phase) form
    records = {(float(h), float(round(w, 9)), i): complex(project[k, j, i])
               for k, w in enumerate(omegas) for j, h in enumerate(headings) for i in range(6)}
    return table_from_records(records, source, axes="fwd-port-up")


def equation_of_motion(omegas, inertia, added_mass, damping, stiffness, excitation, dissipation=None):
    """Capytaine-form RAOs X[k, h, i] solving (-w^2 (M + A) - i w (B + B_extra) + C) X = F.

    ``inertia``, ``stiffness``, ``dissipation`` (6, 6); ``added_mass``, ``damping`` (W, 6, 6);
    ``excitation`` (W, H, 6): per m of wave amplitude, Capytaine's exp(-i w t) form.
    """
    w = np.asarray(omegas, dtype=float)[:, None, None]
    extra = 0.0 if dissipation is None else np.asarray(dissipation)
    impedance = -w**2 * (inertia + added_mass) - 1j * w * (damping + extra) + stiffness
    return np.linalg.solve(impedance[:, None], excitation[..., None])[..., 0]


def dataset_coefficients(ds, fdim, path):
    """(inertia, added mass, damping, stiffness, excitation) arrays for :func:`equation_of_motion`."""
    if "excitation_force" not in ds.data_vars and {"Froude_Krylov_force", "diffraction_force"} <= set(ds.data_vars):
        ds = ds.assign(excitation_force=ds["Froude_Krylov_force"] + ds["diffraction_force"])
    missing = [v for v in (*MATRICES, "excitation_force") if v not in ds.data_vars]
    if missing:
        raise ValueError(f"{path}: no RAO variable, and no {', '.join(missing)} to compute it from")
    pair = ("influenced_dof", "radiating_dof")
    frequency_dependent = ("added_mass", "radiation_damping")
    m = {name: np.real(_array(ds[name], (fdim, *pair) if name in frequency_dependent else pair, name, path))
         for name in MATRICES}
    force = _array(ds["excitation_force"], (fdim, "wave_direction", "influenced_dof"), "excitation_force", path)
    return m["inertia_matrix"], m["added_mass"], m["radiation_damping"], m["hydrostatic_stiffness"], force


def merge_complex(ds, path):
    """``ds`` with every real array that has a ``complex`` dimension (re, im) made complex."""
    if "complex" not in ds.dims:
        return ds
    labels = [str(v) for v in ds["complex"].values] if "complex" in ds.coords else ["re", "im"]
    if sorted(labels) != ["im", "re"]:
        raise ValueError(f"{path}: the complex dimension is labelled {labels}, not re, im")
    out = ds.drop_dims("complex")          # the split arrays and the labels
    for name in ds.data_vars:
        da = ds[name]
        if "complex" in da.dims:
            part = {label: da.isel(complex=i, drop=True) for i, label in enumerate(labels)}
            out[name] = part["re"] + 1j * part["im"]
    return out


def rotation_center(ds, path):
    """The rotation centre the dataset records (Capytaine's axes are the hull frame's: x fwd, y
    port, z up), or None."""
    if "rotation_center" not in ds.variables:
        return None
    da = ds["rotation_center"]
    if "space_coordinate" in da.coords:
        da = da.sel(space_coordinate=["x", "y", "z"])
    centre = np.asarray(da.values, dtype=float).ravel()
    if centre.size != 3:
        raise ValueError(f"{path}: rotation_center has {centre.size} values, not x, y, z: one body only")
    return None if np.isnan(centre).any() else tuple(float(c) for c in centre)


# ---- reading -----------------------------------------------------------------------
def _open(path):
    try:
        import xarray as xr
    except ImportError:
        raise ValueError(f"{path}: reading a Capytaine dataset needs xarray, install it with "
                         "pip install '.[bem]'") from None
    from ..input_file import check_input_file
    check_input_file(path, what="Capytaine dataset")
    try:
        with xr.open_dataset(path) as ds:
            return ds.load()
    except Exception as err:      # each backend raises its own (OSError, ValueError, TypeError...)
        reason = (str(err).strip().splitlines() or [type(err).__name__])[0]
        raise ValueError(f"{path}: not a netCDF dataset xarray can read ({reason.split('. ')[0]})") from None


def _check_zero_speed(ds, path):
    if "forward_speed" in ds.variables:
        speed = np.asarray(ds["forward_speed"].values, dtype=float)
        if np.any(speed != 0):
            raise ValueError(f"{path}: forward speed {np.max(np.abs(speed)):g} m/s: only zero-speed RAOs are "
                             "read (with speed the encounter frequency is not the wave frequency)")


def _frequency_dim(ds, path):
    """The dimension ``omega`` runs along (omega itself, or period, freq... Capytaine's main one)."""
    if "omega" not in ds.variables:
        raise ValueError(f"{path}: no omega: not a Capytaine dataset of frequency-domain results")
    dims = ds["omega"].dims
    if len(dims) != 1 or ds.sizes[dims[0]] < 2:
        raise ValueError(f"{path}: omega must run along one dimension with at least two frequencies")
    return dims[0]


def _rao_variable(ds):
    return next((name for name in ("RAO", "rao") if name in ds.data_vars), None)


def _dof_dim(da, name, path):
    found = [d for d in DOF_DIMS if d in da.dims]
    if not found:
        raise ValueError(f"{path}: {name} has no radiating_dof or influenced_dof dimension")
    return found[0]


def _array(da, dims, name, path):
    """``da`` as a numpy array over ``dims``, each DOF dimension in the order of
    :data:`CAPYTAINE_DOFS`; a dimension of one value is dropped, one of several refused."""
    for dim in da.dims:
        if dim not in dims:
            if da.sizes[dim] > 1:
                raise ValueError(f"{path}: {name} varies along {dim} ({da.sizes[dim]} values): keep one")
            da = da.isel({dim: 0})
    for dim in dims:
        if dim not in da.dims:
            raise ValueError(f"{path}: {name} has no {dim} dimension")
        if dim in DOF_DIMS:
            da = da.isel({dim: _dof_index(da[dim].values, dim, name, path)})
    return _complex_of_compound(np.asarray(da.transpose(*dims).values))


def _complex_of_compound(values):
    """Complex values stored as a compound of two floats (h5py's layout, which h5netcdf writes
    and the netCDF4 library reads back as a structured array) as complex numbers."""
    names = values.dtype.names
    if names is None or len(names) != 2:
        return values
    real, imag = names
    return values[real].astype(float) + 1j * values[imag].astype(float)


def _dof_index(labels, dim, name, path):
    labels = [str(v) for v in labels]
    index = {label.lower(): i for i, label in enumerate(labels)}
    missing = [d for d in CAPYTAINE_DOFS if d.lower() not in index]
    if missing:
        raise ValueError(f"{path}: {name}: no DOF {', '.join(missing)} in {dim} (it has "
                         f"{', '.join(labels) or 'none'}; one rigid body, Capytaine's DOF names)")
    return [index[d.lower()] for d in CAPYTAINE_DOFS]


def _ascending(omegas, values, path):
    """Frequencies ascending (a period-ordered dataset comes descending); refused if not monotonic."""
    omegas = np.asarray(omegas, dtype=float)
    if not np.all(np.isfinite(omegas)) or np.any(omegas <= 0):
        raise ValueError(f"{path}: omega must be positive and finite (omega = 0 and inf have no wave): "
                         f"{omegas.min():g} .. {omegas.max():g} rad/s")
    step = np.diff(omegas)
    if np.any(step == 0):
        k = int(np.flatnonzero(step == 0)[0])
        raise ValueError(f"{path}: omega {omegas[k]:g} rad/s comes twice")
    if not (np.all(step > 0) or np.all(step < 0)):
        raise ValueError(f"{path}: the frequencies are not monotonic (omega {', '.join(f'{w:g}' for w in omegas)})")
    if step[0] < 0:
        return omegas[::-1], values[::-1]
    return omegas, values


def _check_finite(values, omegas, directions, path):
    bad = np.argwhere(~np.isfinite(values))
    if bad.size:
        k, h, i = bad[0]
        raise ValueError(f"{path}: {CAPYTAINE_DOFS[i]} RAO is not finite (NaN) at omega {omegas[k]:g} rad/s, "
                         f"wave direction {math.degrees(directions[h]):g} deg ({len(bad)} values)")
