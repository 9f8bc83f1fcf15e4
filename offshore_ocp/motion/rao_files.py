"""The RAO table a sea uses: a file (CSV, WAMIT ``.4``, Capytaine netCDF), a hull, or the shipped one.

Every reader gives a :class:`~.rao.RaoTable` in MSS axes about its reference point; the table is
moved to the vessel origin (the hull frame's origin, on the waterline, that the devices' points
refer to) when the file's reference point is elsewhere.
"""
from pathlib import Path

import numpy as np

from .rao import RaoTable, load_rao

#: rao_format of each file extension.
EXTENSIONS = {".csv": "csv", ".4": "wamit", ".nc": "capytaine", ".nc4": "capytaine", ".netcdf": "capytaine"}


def rao_format_of(path, rao_format=None):
    """``rao_format``, or the one the extension names."""
    if rao_format is not None:
        return rao_format
    suffix = Path(path).suffix.lower()
    if suffix not in EXTENSIONS:
        raise ValueError(f"{path}: cannot tell the format from the extension {suffix or '(none)'!r}: set "
                         f"rao_format (csv, wamit or capytaine) or name it {', '.join(EXTENSIONS)}")
    return EXTENSIONS[suffix]


def read_rao_file(path, rao_format=None, axes="mss", wamit_ulen=None, reference_point=None):
    """The table of a file, about the vessel origin.

    ``reference_point`` (x fwd, y port, z up, m): the point the file's RAOs are about; None:
    the one the file states (WAMIT's .out, Capytaine's rotation centre), else the origin.
    """
    kind = rao_format_of(path, rao_format)
    stated = None
    if kind == "csv":
        table = RaoTable.from_csv(path, axes=axes)
    elif kind == "wamit":
        from .rao_wamit import read_wamit
        table, stated = read_wamit(path, ulen=wamit_ulen)
    else:
        from .rao_capytaine import read_capytaine
        table, stated = read_capytaine(path)
    point = stated if reference_point is None else reference_point
    return about_origin(table, point)


def about_origin(table, reference_point):
    """``table`` (about ``reference_point``, x fwd, y port, z up) moved to the origin."""
    if reference_point is None or not np.any(reference_point):
        return table
    x, y, z = (float(c) for c in reference_point)
    return table.at_point((-x, y, z))      # origin - point, in MSS axes (x fwd, y stbd, z down)


def sea_rao_table(keys, hull=None):
    """The table of a sea's RAO keys (``rao_file`` ...), else of ``hull``, else the shipped one.

    Errors name the key: ``rao_file: <file>:<line>: <reason>``, ``hull...: <reason>``.
    """
    if keys is not None and keys.rao_file is not None:
        try:
            return read_rao_file(keys.rao_file, keys.rao_format, keys.rao_axes, keys.wamit_ulen,
                                 keys.rao_reference_point)
        except ValueError as err:
            raise ValueError(f"rao_file: {err}") from None
    if hull is not None:
        from .hull import hull_rao_table
        return hull_rao_table(hull)
    return load_rao()
