"""Result files: summary.json (with provenance), trajectories.csv, and atomic writing.

Files are first written into a fresh temporary folder beside the output folder and
moved into place only when all of them exist, so a failed run leaves nothing half-written.
"""
import csv
import hashlib
import json
import os
import platform
import shutil
import tempfile
from datetime import datetime, timezone
from pathlib import Path

import numpy as np

from . import signals


def provenance(source=None):
    """What produced a result: problem file (and its hash), versions, machine."""
    import casadi
    import scipy

    from ..version import __version__
    info = {"offshore_ocp": __version__, "casadi": casadi.__version__, "numpy": np.__version__,
            "scipy": scipy.__version__, "python": platform.python_version(),
            "machine": platform.machine(), "cpu_count": os.cpu_count(),
            "created_utc": datetime.now(timezone.utc).isoformat(timespec="seconds")}
    if source:
        info["problem_file"] = str(source)
        try:
            info["problem_sha256"] = hashlib.sha256(Path(source).read_bytes()).hexdigest()
        except OSError:
            pass
    return info


def _plain(value, non_finite=str):
    """JSON-ready copy: numpy scalars/arrays to Python; a non-finite float becomes
    ``non_finite(v)`` (default its string, "inf"; ``lambda v: None`` writes null)."""
    if isinstance(value, dict):
        return {str(k): _plain(v, non_finite) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v, non_finite) for v in value]
    if isinstance(value, np.ndarray):
        return _plain(value.tolist(), non_finite)
    if isinstance(value, (np.floating, float)):
        v = float(value)
        return v if np.isfinite(v) else non_finite(v)
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, str)) or value is None:
        return value
    return str(value)


def write_json(path, data, indent=2, non_finite=str):
    Path(path).write_text(json.dumps(_plain(data, non_finite), indent=indent) + "\n")


def write_csv(path, columns):
    """columns: name -> 1-D array, all the same length."""
    names = list(columns)
    rows = np.column_stack([np.asarray(columns[n], dtype=float) for n in names])
    with open(path, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(names)
        for row in rows:
            writer.writerow([f"{v:.10g}" for v in row])


def read_csv(path):
    """A CSV written by :func:`write_csv` as a dict of column arrays."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    names, values = rows[0], np.array(rows[1:], dtype=float)
    return {n: values[:, i] for i, n in enumerate(names)}


class AtomicOutput:
    """``with AtomicOutput(dir) as tmp: write files into tmp`` -> moved into dir on success."""

    def __init__(self, out_dir):
        self.out_dir = Path(out_dir)

    def __enter__(self):
        parent = self.out_dir.resolve().parent
        self.made = [p for p in (parent, *parent.parents) if not p.exists()]     # deepest first
        parent.mkdir(parents=True, exist_ok=True)
        self.tmp = Path(tempfile.mkdtemp(prefix=f".{self.out_dir.name}.", dir=parent))
        return self.tmp

    def __exit__(self, exc_type, exc, tb):
        moved = False
        try:
            if exc_type is None:
                signals.check()                    # a Ctrl-C swallowed on the way: nothing moved in
                self.out_dir.mkdir(parents=True, exist_ok=True)
                files = sorted(self.tmp.iterdir())
                blocked = [f.name for f in files if (self.out_dir / f.name).is_dir()]
                if blocked:                        # checked before the first move: all or nothing
                    raise OSError(f"{self.out_dir / blocked[0]} is a folder; nothing written")
                for f in files:
                    os.replace(f, self.out_dir / f.name)
                moved = True
        finally:
            shutil.rmtree(self.tmp, ignore_errors=True)
            if not moved:                          # nothing written: the folders made for it go too
                for folder in self.made:
                    try:
                        folder.rmdir()
                    except OSError:
                        break
        return False
