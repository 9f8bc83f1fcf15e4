"""The files of ``ocp operability``: cases.csv (one row per case) and where the study lives.

``cases.csv`` holds every float as Python's shortest repr, so two runs that computed the
same numbers write the same text, digit for digit.
"""
import csv
import math
from pathlib import Path


def _cell(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else str(value)
    return "" if value is None else str(value)


def write_cases_csv(path, rows):
    if not rows:
        Path(path).write_text("")
        return
    names = list(rows[0])
    with open(path, "w", newline="", encoding="utf-8") as f:
        writer = csv.writer(f)
        writer.writerow(names)
        for row in rows:
            writer.writerow([_cell(row[n]) for n in names])


def scatter_path(cfg, problem_path):
    """``operability.scatter.file`` resolved against the problem file's folder (None: shipped)."""
    file = cfg.operability.scatter.file
    if file is None:
        return None
    path = Path(file)
    return path if path.is_absolute() else Path(problem_path).parent / path
