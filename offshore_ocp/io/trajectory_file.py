"""A trajectories.csv read back for ``ocp verify --from``: the drive ``ocp solve`` wrote, checked
to be that and to fit the problem file before the full model replays it."""
import csv

import numpy as np

from ..input_file import read_input_text

MAX_BYTES = 200 * 2**20       # a 3600 s horizon at 1 ms steps and ten columns is about 60 MB


def read_trajectories(path, columns, horizon_s):
    """{column: array} of the file, or ValueError("<path>: reason") naming what is wrong."""
    text = read_input_text(path, limit=MAX_BYTES, what="trajectories.csv of ocp solve")
    if not text.endswith("\n"):
        raise ValueError(f"{path}: the last line has no end: the file is cut off")
    rows = list(csv.reader(text.splitlines()))
    names = rows[0] if rows else []
    missing = [c for c in columns if c not in names]
    if missing:
        raise ValueError(f"{path}: missing columns {missing}: not a trajectories.csv of this device")
    values = _numbers(rows, path)
    table = {n: values[:, i] for i, n in enumerate(names)}
    _check_time(table["t_s"], path, horizon_s)
    return table


def _numbers(rows, path):
    if len(rows) < 3:
        n = max(len(rows) - 1, 0)
        raise ValueError(f"{path}: {n} row{'' if n == 1 else 's'}; a trajectory needs at least two")
    width = len(rows[0])
    for line, row in enumerate(rows[1:], start=2):
        if len(row) != width:
            raise ValueError(f"{path}:{line}: {len(row)} values, the header has {width}")
    try:
        values = np.array(rows[1:], dtype=float)
    except ValueError:
        raise ValueError(f"{path}: a value is not a number") from None
    bad = np.argwhere(~np.isfinite(values))
    if bad.size:
        row, col = bad[0]
        raise ValueError(f"{path}:{row + 2}: {rows[0][col]} is not finite ({rows[row + 1][col]})")
    return values


def _check_time(t, path, horizon_s):
    if abs(t[0]) > 1e-9:
        raise ValueError(f"{path}: t_s starts at {t[0]:g} s, not 0")
    step = np.diff(t)
    if np.any(step <= 0):
        line = int(np.argmax(step <= 0)) + 3
        raise ValueError(f"{path}:{line}: t_s does not increase")
    if abs(t[-1] - horizon_s) > 1e-6 * max(horizon_s, 1.0):
        raise ValueError(f"{path}: t_s ends at {t[-1]:g} s, the problem file's horizon_s is {horizon_s:g} s")
    if np.ptp(step) > 1e-6 * step.mean():
        raise ValueError(f"{path}: t_s is not an even grid (steps {step.min():g} to {step.max():g} s)")
