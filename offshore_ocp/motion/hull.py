"""The RAO table of a hull (``vessel.hull``): computed with Capytaine once, then read from the
disk cache.

:mod:`.hull_bem` computes the table (mesh, hydrostatics, BEM, equation of motion, the
conventions), :mod:`.hull_cache` keeps it. Neither imports Capytaine at module import: only a
hull that is computed needs it (``pip install '.[bem]'``).
"""
from pathlib import Path

from . import hull_bem
from .hull_cache import hull_key, hulls_folder, load_table, store_table


def hull_rao_table(hull, cache_dir=None, progress=False):
    """The :class:`~.rao.RaoTable` (MSS axes, about the hull frame's origin) of a
    :class:`~offshore_ocp.schema.hull.HullConfig`.

    ``cache_dir``: the folder of the cache entries (None: :func:`~.hull_cache.hulls_folder`);
    ``progress``: a progress bar over the frequencies while computing.
    """
    key = hull_key(hull)
    path = Path(cache_dir if cache_dir is not None else hulls_folder()) / f"{key}.npz"
    table = load_table(path, key)
    if table is None:
        table = hull_bem.hull_rao(hull, progress)
        store_table(path, key, table)
    return table
