"""Reading a hindcast: the shipped NORA10 series, a user's CSV and netCDF, and the refusals."""
import gzip

import numpy as np
import pytest

from offshore_ocp.analysis.hindcast import HindcastError, default_hindcast_file, read_hindcast

HEADER = "time,hs_m,tp_s,dirp_deg\n"


def test_the_shipped_series_is_as_its_readme_says():
    h = read_hindcast()
    d = h.describe()
    assert d["steps"] == 64280 and d["step_h"] == 3.0 and d["gap_steps"] == 0 and d["missing_steps"] == 0
    assert d["start_utc"] == "1958-01-01T00:00:00" and d["end_utc"] == "1979-12-31T21:00:00"
    assert np.nanmax(h.hs_m) == pytest.approx(13.4) and np.nanmax(h.tp_s) == pytest.approx(21.8)
    # the first row: total sea HS 1.9, TP 9.2, DIRP 317 (not the wind sea's or swell's)
    assert (h.hs_m[0], h.tp_s[0], h.direction_deg[0]) == (1.9, 9.2, 317.0)
    text = gzip.decompress(default_hindcast_file().read_bytes())
    import hashlib
    assert hashlib.sha256(text).hexdigest() == "14f184062645314b1b3465eba7d64d3f5cc6da0dd583ae723687aad6dc4e9f7e"


def test_a_csv_with_a_time_column_and_a_gap(tmp_path):
    path = tmp_path / "s.csv"
    path.write_text(HEADER + "2000-01-01T00:00Z,1.0,8,270\n2000-01-01 03:00,1.5,9,\n"
                    "2000-01-01T09:00,2.0,10,280\n")
    h = read_hindcast(path)
    assert h.step_s == 10800.0 and h.gaps == 1
    np.testing.assert_array_equal(np.isnan(h.hs_m), [False, False, True, False])
    assert np.isnan(h.direction_deg[1])                  # an empty cell is a missing value
    assert h.months.tolist() == [1, 1, 1, 1]


def test_a_csv_with_year_month_day_hour(tmp_path):
    path = tmp_path / "s.csv"
    path.write_text("YEAR,M,D,H,HS,TP\n1999,12,31,21,1,8\n2000,1,1,0,1,8\n")
    h = read_hindcast(path)
    assert h.direction_deg is None and h.months.tolist() == [12, 1]


def test_a_netcdf_file_as_metocean_api_writes(tmp_path):
    xr = pytest.importorskip("xarray")
    times = np.arange("2001-01-01T00", "2001-01-02T00", 3, dtype="datetime64[h]").astype("datetime64[ns]")
    ds = xr.Dataset({"hs": ("time", np.full(8, 1.2)), "tp": ("time", np.full(8, 9.0)),
                     "Pdir": ("time", np.full(8, 200.0))}, coords={"time": times})
    path = tmp_path / "s.nc"
    ds.to_netcdf(path)
    h = read_hindcast(path)
    assert h.hs_m.size == 8 and h.step_s == 10800.0 and h.direction_deg[0] == 200.0


@pytest.mark.parametrize("rows, message", [
    ("2000-01-01T00:00,1,8,0\n2000-01-01T00:00,1,8,0\n", "row 3: time 2000-01-01T00:00:00 repeats the row before"),
    ("2000-01-01T03:00,1,8,0\n2000-01-01T00:00,1,8,0\n", "row 3: .* goes back in time"),
    ("2000-01-01T00:00,1,8,0\n2000-01-01T03:00,1,8,0\n2000-01-01T04:00,1,8,0\n",
     "row 4: a step of 1 h is not a whole number of the series' step \\(3 h\\)"),
    ("2000-01-01T00:00,0,8,0\n2000-01-01T03:00,1,8,0\n", "row 2: Hs 0 is outside \\(0, 30\\]"),
    ("2000-01-01T00:00,1,8,0\n2000-01-01T03:00,31,8,0\n", "row 3: Hs 31 is outside"),
    ("2000-01-01T00:00,1,0.5,0\n2000-01-01T03:00,1,8,0\n", "row 2: Tp 0.5 is outside \\[1, 40\\]"),
    ("2000-01-01T00:00,1,41,0\n2000-01-01T03:00,1,8,0\n", "row 2: Tp 41 is outside"),
    ("2000-01-01T00:00,1,8,400\n2000-01-01T03:00,1,8,0\n", "row 2: wave direction 400 is outside"),
    ("2000-01-01T00:00,1,x,0\n2000-01-01T03:00,1,8,0\n", "row 2: tp_s 'x' is not a number"),
    ("2000-13-01T00:00,1,8,0\n2000-01-01T03:00,1,8,0\n", "row 2: time .* is not an ISO 8601"),
    ("2000-01-01T00:00,1,8\n", "row 2: 3 cells, the header has 4"),
    ("2000-01-01T00:00,1,8,0\n", "at least two times"),
])
def test_bad_rows_are_refused_by_row(tmp_path, rows, message):
    path = tmp_path / "s.csv"
    path.write_text(HEADER + rows)
    with pytest.raises(HindcastError, match=message) as err:
        read_hindcast(path)
    assert "\n" not in str(err.value) and str(path) in str(err.value)


@pytest.mark.parametrize("text, message", [
    ("time,tp_s\n2000-01-01T00:00,8\n", "no hs_m or hs column"),
    ("time,hs_m\n2000-01-01T00:00,8\n", "no tp_s or tp column"),
    ("when,hs_m,tp_s\n2000-01-01T00:00,1,8\n2000-01-01T03:00,1,8\n", "no time column"),
    ("year,month,day,hour,hs,tp\n2000,2,30,0,1,8\n2000,3,1,0,1,8\n", "row 2: the date 2000 2 30 0 is not a date"),
    ("time,hs_m,tp_s\n", "a header row and at least one row"),
])
def test_missing_columns_and_bad_dates_are_refused(tmp_path, text, message):
    path = tmp_path / "s.csv"
    path.write_text(text)
    with pytest.raises(HindcastError, match=message):
        read_hindcast(path)


def test_unreadable_files_are_refused(tmp_path):
    with pytest.raises(HindcastError, match="no such hindcast file"):
        read_hindcast(tmp_path / "none.csv")
    with pytest.raises(HindcastError, match="a directory, not a hindcast file"):
        read_hindcast(tmp_path)
    bad = tmp_path / "b.csv"
    bad.write_bytes(b"\xff\xfe\x00garbage")
    with pytest.raises(HindcastError, match="not UTF-8"):
        read_hindcast(bad)
    broken = tmp_path / "c.nc"
    broken.write_bytes(b"CDF\x01" + b"\x00" * 10)
    with pytest.raises(HindcastError, match="c.nc: (no time variable|cannot read the netCDF)"):
        read_hindcast(broken)


def test_a_nora10_row_cut_short_is_refused(tmp_path):
    lines = gzip.decompress(default_hindcast_file().read_bytes()).decode().splitlines()[:10]
    lines[7] = " ".join(lines[7].split()[:-1])
    path = tmp_path / "n.txt"
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(HindcastError, match="line 8: 26 values, the header names 27"):
        read_hindcast(path)
