"""The disk cache of the hulls' RAO tables: a BEM run is done once per hull, not per process.

An entry is ``<folder>/<key>.npz``, the key the sha256 of what the table depends on: this
module's :data:`KEY_FORMAT`, Capytaine's version, the HullConfig as JSON and the mesh file's
bytes (a mesh edited in place is a new entry). The folder: ``$OFFSHORE_OCP_CACHE/hulls``, else
``$XDG_CACHE_HOME/offshore_ocp/hulls``, else ``~/.cache/offshore_ocp/hulls`` (the caches' root,
:mod:`offshore_ocp.cache_folder`).

An entry is written under a temporary name beside it and renamed into place (``os.replace``,
atomic): two processes computing one hull each write their own file, the last rename wins, and
an interrupted write leaves no half entry. An entry that cannot be read (truncated, damaged: the
zip's CRCs, or of another key) counts as absent: the table is computed and the entry written
again. A folder that cannot be written leaves the table uncached, computed each time.
"""
import hashlib
import os
import tempfile
import zipfile
from importlib import metadata
from pathlib import Path

import numpy as np

from ..cache_folder import cache_root
from .hull_bem import NEEDS_CAPYTAINE
from .rao import RaoTable

#: Bump when the computation (hull_bem) or the entry's layout changes: old entries are not hit.
KEY_FORMAT = "1"


def hulls_folder():
    """The cache folder of the hull tables (module docstring); not created."""
    return cache_root() / "hulls"


def hull_key(hull):
    """sha256 (hex) of what the hull's table depends on (module docstring)."""
    digest = hashlib.sha256()
    for part in (KEY_FORMAT, capytaine_version(), hull.model_dump_json()):
        digest.update(part.encode() + b"\0")
    digest.update(mesh_bytes(hull))
    return digest.hexdigest()


#: a hull's panel mesh of 10^6 panels is about 100 MB of text
MESH_BYTES = 256 * 2**20


def capytaine_version():
    """The installed Capytaine's version (read without importing it); ValueError if absent."""
    try:
        return metadata.version("capytaine")
    except metadata.PackageNotFoundError:
        raise ValueError(NEEDS_CAPYTAINE) from None


def mesh_bytes(hull):
    """The mesh file's bytes, b"" for a box."""
    from ..input_file import InputFileError, read_input_bytes
    if hull.mesh is None:
        return b""
    try:
        return read_input_bytes(hull.mesh, limit=MESH_BYTES, what="mesh file")
    except InputFileError as err:
        raise ValueError(f"hull.mesh: {hull.mesh}: {err.reason}") from None


def load_table(path, key):
    """The table of the entry at ``path``, or None if absent, unreadable or of another key."""
    try:
        with np.load(path, allow_pickle=False) as entry:
            if str(entry["key"]) != key:
                return None
            table = RaoTable(entry["headings_deg"], entry["omegas"], entry["values"], source=str(entry["source"]))
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile):
        return None
    return table if np.all(np.isfinite(table.values)) else None


def store_table(path, key, table):
    """Write the entry atomically; False (nothing written) if the folder is not writable."""
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        handle, temporary = tempfile.mkstemp(prefix=f".{path.stem[:16]}-", suffix=".tmp", dir=path.parent)
    except OSError:
        return False
    try:
        with os.fdopen(handle, "wb") as f:
            np.savez(f, key=np.array(key), headings_deg=table.headings_deg, omegas=table.omegas,
                     values=table.values, source=np.array(table.source))
        os.replace(temporary, path)
    except OSError:
        Path(temporary).unlink(missing_ok=True)
        return False
    return True
