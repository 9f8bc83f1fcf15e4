"""Wave scatter diagrams (Hs, Tp) and the workability an operability limit gives on one.

A diagram is a table of the share of time in each (Hs bin, Tp bin) cell. The shipped
example is the scatter table in the metocean-stats format (MET Norway's hindcast,
``offshore_ocp/data/metocean/``): a header row ``HS/TP, "a-b | P%", ...`` with the Tp bins,
then one row per Hs bin ``"lo-hi | P%", cell %, ...``, highest Hs first.

Workability (DNV-ST-N001's weather-restricted operations): the share of time in the cells
where the operation can go on, a cell counting when its Hs bin's upper edge does not
exceed the operational limit alpha x limiting Hs at the bin's Tp centre. The upper edge is
the conservative reading of a bin: every sea state in it is at most that high.
"""
import csv
import io
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np

from ..analysis.limit_rule import limit_in_tp


@dataclass(frozen=True)
class ScatterDiagram:
    """Shares of time per (Hs, Tp) cell, Hs bins ascending along rows, Tp bins along columns."""

    hs_edges_m: np.ndarray          # n_hs + 1 ascending bin edges, m
    tp_edges_s: np.ndarray          # n_tp + 1 ascending bin edges, s
    probability: np.ndarray         # n_hs x n_tp shares of time, as fractions (sum <= 1)
    source: str = ""
    tp_points_s: np.ndarray | None = None   # the Tp each column stands for (default: bin centres)

    @property
    def tp_centres_s(self):
        if self.tp_points_s is not None:
            return self.tp_points_s
        return (self.tp_edges_s[:-1] + self.tp_edges_s[1:]) / 2

    @property
    def total(self):
        return float(self.probability.sum())


def default_scatter_file():
    return Path(str(resources.files("offshore_ocp") / "data" / "metocean" / "hs_tp_scatter_metno_hindcast.csv"))


def _bin(label, path):
    """(lo, hi) of a ``"lo-hi | P%"`` label."""
    try:
        lo, hi = label.split("|")[0].strip().split("-")
        return float(lo), float(hi)
    except ValueError:
        raise ValueError(f"{path}: {label!r} is not a bin 'lo-hi | P%'") from None


def _edges(bins, path, what):
    lows, highs = np.array([b[0] for b in bins]), np.array([b[1] for b in bins])
    if np.any(highs <= lows) or np.any(np.abs(lows[1:] - highs[:-1]) > 1e-9):
        raise ValueError(f"{path}: the {what} bins are not contiguous and ascending")
    return np.r_[lows, highs[-1]]


def _rows(path):
    """The non-empty CSV rows of a scatter table, read through the reader of every input file
    (a regular file within :data:`~offshore_ocp.input_file.TABLE_BYTES`, UTF-8)."""
    from ..input_file import read_input_text
    text = read_input_text(path, what="scatter table")
    try:
        return [r for r in csv.reader(io.StringIO(text, newline="")) if r]
    except csv.Error as err:
        raise ValueError(f"{path}: not a CSV table ({err})") from None


def read_metocean_stats(path=None):
    """The diagram of a scatter table in the metocean-stats format (default: the shipped one)."""
    path = Path(path) if path is not None else default_scatter_file()
    return _metocean_stats(_rows(path), path)


def _metocean_stats(rows, path):
    if len(rows) < 2 or not rows[0] or rows[0][0].strip().upper() != "HS/TP":
        raise ValueError(f"{path}: not a metocean-stats scatter table (first cell must be HS/TP)")
    tp_bins = [_bin(c, path) for c in rows[0][1:]]
    hs_bins, cells = [], []
    for r in rows[1:]:
        if len(r) != len(tp_bins) + 1:
            raise ValueError(f"{path}: row {r[0]!r} has {len(r) - 1} cells, the header {len(tp_bins)} bins")
        hs_bins.append(_bin(r[0], path))
        cells.append([float(c) for c in r[1:]])
    order = np.argsort([b[0] for b in hs_bins])
    hs_bins = [hs_bins[i] for i in order]
    probability = np.asarray(cells, dtype=float)[order] / 100.0
    if not np.all(np.isfinite(probability)) or np.any(probability < 0) or probability.sum() > 1 + 1e-6:
        raise ValueError(f"{path}: cell percentages must be finite, >= 0 and sum to at most 100")
    return ScatterDiagram(_edges(hs_bins, path, "Hs"), _edges(tp_bins, path, "Tp"), probability, str(path))


LONG_COLUMNS = ("hs_m", "tp_s", "probability")


def read_long_format(path):
    """The diagram of a long table ``hs_m, tp_s, probability[, heading_deg]``, one row per
    sea state (probabilities as fractions; several rows of one (Hs, Tp), e.g. one per
    heading, add up). A row's Hs is read as its bin's upper edge (the bin reaching down to
    the next lower Hs of the table, or 0), its Tp as the column's Tp; the Tp bins' edges
    lie halfway between the table's Tp values."""
    path = Path(path)
    return _long_format(_rows(path), path)


def _long_format(rows, path):
    header = [c.strip() for c in rows[0]] if rows else []
    missing = [c for c in LONG_COLUMNS if c not in header]
    if missing:
        raise ValueError(f"{path}: a long-format scatter table needs the columns {', '.join(LONG_COLUMNS)} "
                         f"(missing {missing[0]})")
    idx = [header.index(c) for c in LONG_COLUMNS]
    try:
        data = np.array([[float(r[i]) for i in idx] for r in rows[1:]], dtype=float)
    except (ValueError, IndexError):
        raise ValueError(f"{path}: every row needs a number in {', '.join(LONG_COLUMNS)}") from None
    if data.size == 0 or not np.all(np.isfinite(data)) or np.any(data[:, :2] <= 0) or np.any(data[:, 2] < 0):
        raise ValueError(f"{path}: Hs and Tp must be finite and positive, probabilities >= 0 (and some rows)")
    if data[:, 2].sum() > 1 + 1e-6:
        raise ValueError(f"{path}: the probabilities sum to {data[:, 2].sum():.6g}, above 1")
    hs, tp = np.unique(data[:, 0]), np.unique(data[:, 1])
    probability = np.zeros((hs.size, tp.size))
    np.add.at(probability, (np.searchsorted(hs, data[:, 0]), np.searchsorted(tp, data[:, 1])), data[:, 2])
    mid = (tp[1:] + tp[:-1]) / 2
    half = (tp[1] - tp[0]) / 2 if tp.size > 1 else 0.5
    tail = (tp[-1] - tp[-2]) / 2 if tp.size > 1 else 0.5
    tp_edges = np.r_[tp[0] - half, mid, tp[-1] + tail]
    return ScatterDiagram(np.r_[0.0, hs], tp_edges, probability, str(path), tp_points_s=tp)


def read_scatter(path=None):
    """The diagram of ``path`` in either format (told by its first cell), or the shipped one."""
    if path is None:
        return read_metocean_stats()
    path = Path(path)
    rows = _rows(path)
    first = rows[0] if rows else [""]
    if first and first[0].strip().upper() == "HS/TP":
        return _metocean_stats(rows, path)
    return _long_format(rows, path)


def workable(diagram, tp_s, limiting_hs_m, alpha=1.0):
    """The n_hs x n_tp mask of cells below the operational limit alpha x limiting Hs.

    ``tp_s``, ``limiting_hs_m``: the operability table's Tp values and limiting Hs there, read
    between them by the rule of ``limit_rule.py`` (the one the weather windows use).
    """
    limit = alpha * limit_in_tp(tp_s, limiting_hs_m, diagram.tp_centres_s)
    return diagram.hs_edges_m[1:, None] <= limit[None, :] + 1e-12


def workability(diagram, tp_s, limiting_hs_m, alpha=1.0):
    """The share of the diagram's time in workable cells, as a fraction of its total."""
    mask = workable(diagram, tp_s, limiting_hs_m, alpha)
    return float(diagram.probability[mask].sum() / diagram.total)
