"""A wave hindcast (or buoy) time series: Hs, Tp and the wave direction every step.

Three forms are read:

- the NORA10 text of metocean-stats (the shipped series, ``nora10_hindcast_1958_1979_3h.txt.gz``):
  header lines, then ``YEAR M D H ...`` rows; the first ``HS``, ``TP`` and ``DIRP`` columns
  after the header's ``YEAR`` are the total sea's;
- a CSV with a header row: a ``time`` column (ISO 8601, UTC) or ``year, month, day, hour``
  columns (also ``YEAR M D H``), and ``hs_m`` (or ``hs``), ``tp_s`` (or ``tp``) and, optionally,
  ``dirp_deg`` (or ``dirp``, ``direction_deg``): the direction waves come from, nautical;
- netCDF, through xarray (as metocean-api writes it): a ``time`` coordinate and the variables
  named in :data:`NETCDF_NAMES`.

The series is checked strictly: times strictly ascending, one step (a later interval a whole
multiple of it is a gap; any other interval is refused), Hs in (0, 30] m, Tp in [1, 40] s,
directions in [0, 360] deg. A gap or an empty value is kept as a missing step (NaN on the
regular grid): it is no workable time and breaks every window across it.
"""
import hashlib
import io
import math
import zlib
from dataclasses import dataclass, replace
from importlib import resources
from pathlib import Path

import numpy as np

HS_RANGE_M = (0.0, 30.0)          # Hs must be > 0 and <= 30 m
TP_RANGE_S = (1.0, 40.0)
DIRECTION_RANGE_DEG = (0.0, 360.0)
MAX_BYTES = 512 * 1024 * 1024
CSV_NAMES = {"hs": ("hs_m", "hs"), "tp": ("tp_s", "tp"), "direction": ("dirp_deg", "dirp", "direction_deg")}
NETCDF_NAMES = {"hs": ("hs", "HS", "VHM0", "swh"), "tp": ("tp", "TP", "VTPK"),
                "direction": ("Pdir", "thq", "dirp", "DIRP", "VMDR", "mwd")}
DATE_COLUMNS = (("year", "month", "day", "hour"), ("year", "m", "d", "h"))


class HindcastError(ValueError):
    """A series that cannot be used; one line naming the file and the row or column."""


@dataclass(frozen=True)
class Hindcast:
    """A series on a regular grid of ``step_s`` from ``start``; missing steps are NaN."""

    start: np.datetime64            # the first step's time, UTC
    step_s: float
    hs_m: np.ndarray
    tp_s: np.ndarray
    direction_deg: np.ndarray | None  # coming from, nautical (None: the file has none)
    source: str
    sha256: str
    gaps: int = 0                     # steps added on the grid where the file had no row

    @property
    def times(self):
        return self.start + (np.arange(self.hs_m.size) * self.step_s).astype("timedelta64[s]")

    @property
    def months(self):
        """The calendar month (1-12) of every step."""
        return self.times.astype("datetime64[M]").astype(int) % 12 + 1

    @property
    def missing(self):
        """The steps with no usable Hs or Tp."""
        return ~(np.isfinite(self.hs_m) & np.isfinite(self.tp_s))

    def describe(self):
        end = self.start + np.timedelta64(int((self.hs_m.size - 1) * self.step_s), "s")
        return {"source": self.source, "sha256": self.sha256, "start_utc": str(self.start),
                "end_utc": str(end), "step_h": self.step_s / 3600.0, "steps": int(self.hs_m.size),
                "gap_steps": self.gaps, "missing_steps": int(self.missing.sum()),
                "has_direction": self.direction_deg is not None}


def default_hindcast_file():
    return Path(str(resources.files("offshore_ocp") / "data" / "metocean" / "nora10_hindcast_1958_1979_3h.txt.gz"))


def read_hindcast(path=None):
    """The series of ``path`` (NORA10 text, CSV or netCDF, told by its content), or the shipped one."""
    shipped = path is None
    path = default_hindcast_file() if shipped else Path(path)
    data = _bytes(path)
    digest = hashlib.sha256(data).hexdigest()
    if data[:4] in (b"CDF\x01", b"CDF\x02") or data[:8] == b"\x89HDF\r\n\x1a\n":
        columns = _netcdf(path)
    else:
        if data[:2] == b"\x1f\x8b":
            data = _gunzip(path, data)
        try:
            text = data.decode("utf-8-sig")
        except UnicodeDecodeError as err:
            raise HindcastError(f"{path}: not UTF-8 text (byte {err.start})") from None
        columns = _nora10(path, text) if _is_nora10(text) else _csv(path, text)
    series = _regular(path, digest, *columns)
    # the shipped file is named as in the package, not by where this machine installed it
    return replace(series, source=f"offshore_ocp/data/metocean/{path.name}") if shipped else series


def _bytes(path):
    from ..input_file import InputFileError, read_input_bytes
    try:
        return read_input_bytes(path, limit=MAX_BYTES, what="hindcast file")
    except InputFileError as err:
        raise HindcastError(f"{path}: {err.reason}") from None


def _gunzip(path, data):
    """The text of a gzip file (of one member or more), at most MAX_BYTES of it: a small
    file may unpack to gigabytes."""
    parts, size = [], 0
    while data:
        unpack = zlib.decompressobj(wbits=16 + zlib.MAX_WBITS)
        try:
            part = unpack.decompress(data, MAX_BYTES + 1 - size)
        except zlib.error as err:
            raise HindcastError(f"{path}: not a readable gzip file ({err})") from None
        size += len(part)
        if size > MAX_BYTES or unpack.unconsumed_tail:
            raise HindcastError(f"{path}: unpacks to more than {MAX_BYTES // 2**20} MiB")
        if not unpack.eof:
            raise HindcastError(f"{path}: not a readable gzip file (cut off)")
        parts.append(part)
        data = unpack.unused_data
    return b"".join(parts)


def _is_nora10(text):
    return any(line.split()[:4] == ["YEAR", "M", "D", "H"] for line in text.splitlines()[:10] if line.strip())


def _nora10(path, text):
    lines = text.splitlines()
    head = next(i for i, line in enumerate(lines[:10]) if line.split()[:4] == ["YEAR", "M", "D", "H"])
    names = lines[head].split()
    idx = [names.index(c) if c in names else None for c in ("HS", "TP", "DIRP")]
    if idx[0] is None or idx[1] is None:
        raise HindcastError(f"{path}: the header (line {head + 1}) has no {'HS' if idx[0] is None else 'TP'} column")
    rows = []
    for n, line in enumerate(lines[head + 1:], start=head + 2):
        if not line.strip():
            continue
        cells = line.split()
        if len(cells) != len(names):
            raise HindcastError(f"{path}: line {n}: {len(cells)} values, the header names {len(names)}")
        rows.append(cells)
    if not rows:
        raise HindcastError(f"{path}: no rows after the header")
    table = np.array(rows)
    times = _dates(path, table[:, 0:4], (head + 2, "line"))
    values = [None if i is None else _numbers(path, table[:, i], names[i], (head + 2, "line")) for i in idx]
    return times, values[0], values[1], values[2], (head + 2, "line")


def _csv(path, text):
    import csv
    try:
        rows = [r for r in csv.reader(io.StringIO(text)) if any(c.strip() for c in r)]
    except csv.Error as err:
        raise HindcastError(f"{path}: not a CSV table ({err})") from None
    if len(rows) < 2:
        raise HindcastError(f"{path}: a CSV hindcast needs a header row and at least one row")
    header = [c.strip().lower() for c in rows[0]]
    width = len(header)
    for n, r in enumerate(rows[1:], start=2):
        if len(r) != width:
            raise HindcastError(f"{path}: row {n}: {len(r)} cells, the header has {width}")
    table = np.array([[c.strip() for c in r] for r in rows[1:]])
    found = {key: next((header.index(n) for n in names if n in header), None) for key, names in CSV_NAMES.items()}
    for key in ("hs", "tp"):
        if found[key] is None:
            raise HindcastError(f"{path}: no {' or '.join(CSV_NAMES[key])} column")
    times = _csv_times(path, header, table)
    values = {key: None if i is None else _numbers(path, table[:, i], header[i], (2, "row"))
              for key, i in found.items()}
    return times, values["hs"], values["tp"], values["direction"], (2, "row")


def _csv_times(path, header, table):
    if "time" in header:
        text = np.char.rstrip(np.char.replace(table[:, header.index("time")], " ", "T"), "Z")
        text = np.char.replace(text, "+00:00", "")
        try:
            return text.astype("datetime64[s]")
        except ValueError:
            for n, t in enumerate(text, start=2):
                try:
                    np.datetime64(t, "s")
                except ValueError:
                    raise HindcastError(f"{path}: row {n}: time {t!r} is not an ISO 8601 date and time") from None
    for names in DATE_COLUMNS:
        if all(n in header for n in names):
            return _dates(path, table[:, [header.index(n) for n in names]], (2, "row"))
    raise HindcastError(f"{path}: no time column (time, or year, month, day, hour)")


def _dates(path, cells, rows):
    """Times of YEAR M D H cells (whole numbers; the hour may be fractional)."""
    first_row, row = rows
    try:
        numbers = cells.astype(float)
    except ValueError:
        bad = next(i for i, r in enumerate(cells) if not _all_numbers(r))
        raise HindcastError(f"{path}: {row} {first_row + bad}: the date {' '.join(cells[bad])} is not "
                            "numbers") from None
    y, m, d, h = numbers.T
    ok = (y == np.round(y)) & (m == np.round(m)) & (d == np.round(d)) & (1 <= m) & (m <= 12) & (1 <= d) \
        & (d <= 31) & (0 <= h) & (h < 24) & (1800 <= y) & (y <= 2300)
    if not ok.all():
        bad = int(np.argmin(ok))
        raise HindcastError(f"{path}: {row} {first_row + bad}: the date {' '.join(cells[bad])} is not a date")
    months = ((y - 1970) * 12 + (m - 1)).astype(int).astype("datetime64[M]")
    days = months.astype("datetime64[D]") + (d - 1).astype(int).astype("timedelta64[D]")
    check = days.astype("datetime64[M]") != months
    if check.any():
        bad = int(np.argmax(check))
        raise HindcastError(f"{path}: {row} {first_row + bad}: the date {' '.join(cells[bad])} is not a date")
    return days.astype("datetime64[s]") + np.round(h * 3600).astype(int).astype("timedelta64[s]")


def _all_numbers(row):
    try:
        [float(c) for c in row]
        return True
    except ValueError:
        return False


def _numbers(path, cells, name, rows):
    """A column as floats; an empty cell (or NaN) is a missing value."""
    first_row, row = rows
    out = np.full(cells.size, np.nan)
    filled = np.char.str_len(cells.astype(str)) > 0
    try:
        out[filled] = cells[filled].astype(float)
    except ValueError:
        bad = next(i for i, c in enumerate(cells) if c and not _all_numbers([c]))
        raise HindcastError(f"{path}: {row} {first_row + bad}: {name} {str(cells[bad])!r} is not a number") from None
    if np.isinf(out).any():
        raise HindcastError(f"{path}: {row} {first_row + int(np.argmax(np.isinf(out)))}: {name} is infinite")
    return out


def _netcdf(path):
    try:
        import xarray as xr
    except ImportError:
        raise HindcastError(f"{path}: a netCDF hindcast needs xarray (pip install xarray netCDF4)") from None
    try:
        ds = xr.open_dataset(path)
    except Exception as err:  # xarray's backends raise many types for a bad file
        raise HindcastError(f"{path}: cannot read the netCDF file ({type(err).__name__})") from None
    with ds:
        if "time" not in ds.variables:
            raise HindcastError(f"{path}: no time variable")
        found = {key: next((n for n in names if n in ds.variables), None) for key, names in NETCDF_NAMES.items()}
        for key in ("hs", "tp"):
            if found[key] is None:
                raise HindcastError(f"{path}: no {' or '.join(NETCDF_NAMES[key])} variable")
        values = {}
        for key, name in found.items():
            if name is None:
                values[key] = None
                continue
            v = np.asarray(ds[name].values, dtype=float).squeeze()
            if v.ndim != 1:
                raise HindcastError(f"{path}: {name} has {v.ndim} dimensions; one point's series has one (time)")
            values[key] = v
        times = np.asarray(ds["time"].values).astype("datetime64[s]")
    return times, values["hs"], values["tp"], values["direction"], (0, "time index")


def _regular(path, digest, times, hs, tp, direction, rows):
    """The series on its regular grid, every value checked; ``rows``: (the file's row of the
    first time, what a row is called)."""
    first_row, row = rows
    if times.size < 2:
        raise HindcastError(f"{path}: a series needs at least two times")
    step = np.diff(times).astype(np.int64)
    if (step <= 0).any():
        bad = int(np.argmax(step <= 0)) + 1
        what = "repeats the row before" if step[bad - 1] == 0 else "goes back in time"
        raise HindcastError(f"{path}: {row} {first_row + bad}: time {times[bad]} {what}")
    dt = int(step[0])
    if (step % dt != 0).any():
        bad = int(np.argmax(step % dt != 0)) + 1
        raise HindcastError(f"{path}: {row} {first_row + bad}: a step of {step[bad - 1] / 3600:g} h is not a whole "
                            f"number of the series' step ({dt / 3600:g} h)")
    _check_range(path, hs, "Hs", HS_RANGE_M, rows, low_open=True)
    _check_range(path, tp, "Tp", TP_RANGE_S, rows)
    if direction is not None:
        _check_range(path, direction, "wave direction", DIRECTION_RANGE_DEG, rows)
    index = ((times - times[0]).astype(np.int64) // dt).astype(int)
    n = int(index[-1]) + 1

    def on_grid(values):
        if values is None:
            return None
        out = np.full(n, np.nan)
        out[index] = values
        return out

    return Hindcast(times[0], float(dt), on_grid(hs), on_grid(tp), on_grid(direction), str(path), digest,
                    gaps=n - times.size)


def _check_range(path, values, name, bounds, rows, low_open=False):
    low, high = bounds
    first_row, row = rows
    with np.errstate(invalid="ignore"):
        bad = (values <= low if low_open else values < low) | (values > high)
    if bad.any():
        i = int(np.argmax(bad))
        interval = f"({low:g}, {high:g}]" if low_open else f"[{low:g}, {high:g}]"
        raise HindcastError(f"{path}: {row} {first_row + i}: {name} {values[i]:g} is outside {interval}")


def steps_of(hours, step_s):
    """Whole steps that cover ``hours`` (at least one)."""
    return max(1, math.ceil(hours * 3600.0 / step_s - 1e-9))
