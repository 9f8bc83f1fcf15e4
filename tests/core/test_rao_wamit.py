"""WAMIT .4 motion RAOs: written from the shipped table in WAMIT's conventions, read back,
the long-wave physics of WAMIT's axes, the .out companion, and bad files refused."""
import math

import numpy as np
import pytest

from offshore_ocp.motion.irregular import irregular_sea
from offshore_ocp.motion.rao import load_rao
from offshore_ocp.motion.rao_files import rao_format_of, read_rao_file
from offshore_ocp.motion.rao_wamit import read_wamit, write_wamit

ULEN = 83.0
OUT = """ WAMIT  Version 7.4
 Gravity:     9.80665                Length scale:        {ulen}
 Water depth:        infinite
 Body number: N= 1   Total panels:  1200
 XBODY =    {x:.4f} YBODY =    {y:.4f} ZBODY =    {z:.4f} PHIBODY =   {phi:.1f}
"""


def wamit_file(tmp_path, table=None, ulen=ULEN, origin=(0.0, 0.0, 0.0), gravity=None, phi=0.0, out=True):
    path = tmp_path / "vessel.4"
    write_wamit(load_rao() if table is None else table, path, ulen=ulen)
    if out:
        text = OUT.format(ulen=ulen, x=origin[0], y=origin[1], z=origin[2], phi=phi)
        if gravity is not None:
            text = text.replace("9.80665", f"{gravity}")
        path.with_suffix(".out").write_text(text)
    return path


def lines_of(path):
    return path.read_text().splitlines()


def test_round_trip_gives_the_shipped_table_to_1e_9(tmp_path):
    shipped = load_rao()
    table = read_rao_file(wamit_file(tmp_path))          # format from the extension, ULEN from .out
    assert np.array_equal(table.headings_deg, shipped.headings_deg)
    assert np.allclose(table.omegas, shipped.omegas, rtol=1e-12, atol=0)
    scale = np.abs(shipped.values).max()
    assert np.abs(table.values - shipped.values).max() <= 1e-9 * scale


def test_round_trip_motions_equal_the_csv_table_to_1e_9(tmp_path):
    table = read_rao_file(wamit_file(tmp_path))
    a = irregular_sea(2.5, 9.0, 150.0, 3, n_components=200, spreading_s=4.0)
    b = irregular_sea(2.5, 9.0, 150.0, 3, n_components=200, spreading_s=4.0, rao=table)
    t = np.linspace(0.0, 120.0, 601)
    for dof in ("surge", "sway", "heave", "roll", "pitch", "yaw"):
        xa, xb = getattr(a.motion, dof), getattr(b.motion, dof)
        ya, yb = np.asarray(xa(t), dtype=float), np.asarray(xb(t), dtype=float)
        assert np.abs(ya - yb).max() <= 1e-9 * max(np.abs(ya).max(), 1e-12), dof


def _row(path, per_index, beta, mode):
    """The (modulus, phase deg) of one line of a written file."""
    rows = [line.split() for line in lines_of(path)]
    periods = sorted({float(r[0]) for r in rows})
    for r in rows:
        if float(r[0]) == periods[per_index] and float(r[1]) == beta and int(r[2]) == mode:
            return float(r[3]), float(r[4]), float(r[0])
    raise AssertionError("row not found")


def test_written_file_has_wamits_long_wave_physics(tmp_path):
    """In WAMIT's axes (z up, y port, e^{i w t}): long waves lift the hull with the wave (heave
    modulus 1, phase 0) and in head seas (BETA 180) the hull follows the slope, bow down as the
    crest comes: pitch = k A sin(w t), i.e. phase -90 deg, non-dimensional modulus k ULEN."""
    path = wamit_file(tmp_path)
    mod, phase, per = _row(path, -1, 180.0, 3)          # the longest period
    assert mod == pytest.approx(1.0, abs=2e-3) and abs(phase) < 1.0
    mod, phase, per = _row(path, -1, 180.0, 5)
    k = (2 * math.pi / per) ** 2 / 9.81
    assert mod == pytest.approx(k * ULEN, rel=0.05) and phase == pytest.approx(-90.0, abs=2.0)


def test_ulen_given_overrides_the_out_file_and_defaults_to_1(tmp_path):
    shipped = load_rao()
    path = wamit_file(tmp_path, ulen=1.0, out=False)
    table, origin = read_wamit(path)
    assert origin is None
    assert np.abs(table.values - shipped.values).max() <= 1e-9
    path = wamit_file(tmp_path, ulen=40.0, out=False)
    table, _ = read_wamit(path, ulen=40.0)
    assert np.abs(table.values - shipped.values).max() <= 1e-9


def test_body_origin_of_the_out_file_moves_the_rao_to_the_vessel_origin(tmp_path):
    """A table about a point R (XBODY..) is the origin's moved there: read back, it is the
    origin's again. R is forward, to port and above the waterline (x fwd, y port, z up)."""
    shipped = load_rao()
    origin = (12.0, -3.0, 2.5)
    about_r = shipped.at_point((origin[0], -origin[1], -origin[2]))     # MSS axes
    heave_moved = np.abs(about_r.values[2] - shipped.values[2]).max()
    assert heave_moved > 0.05                                           # the move is not nothing
    table = read_rao_file(wamit_file(tmp_path, table=about_r, origin=origin))
    assert np.abs(table.values - shipped.values).max() <= 1e-9
    table = read_rao_file(wamit_file(tmp_path, table=about_r), reference_point=origin)
    assert np.abs(table.values - shipped.values).max() <= 1e-9


def test_at_point_is_the_rigid_body_motion():
    """Heave at a point 10 m forward is heave - 10 pitch (MSS: z down, pitch bow up)."""
    shipped = load_rao()
    moved = shipped.at_point((10.0, 0.0, 0.0))
    assert np.allclose(moved.values[2], shipped.values[2] - 10.0 * shipped.values[4], rtol=0, atol=1e-12)
    assert np.allclose(moved.values[3:], shipped.values[3:], rtol=0, atol=0)


def bad(tmp_path, lines, name="bad.4"):
    path = tmp_path / name
    path.write_text("\n".join(lines) + "\n")
    return path


def test_missing_mode_is_refused_with_the_dof_heading_and_frequency(tmp_path):
    rows = lines_of(wamit_file(tmp_path, out=False))
    kept = [r for i, r in enumerate(rows) if not (i == 3 or i == 9)]     # a roll and another roll
    with pytest.raises(ValueError, match=r"bad\.4: the table is not a full grid: no roll at heading"):
        read_wamit(bad(tmp_path, kept))


def test_missing_heading_is_refused(tmp_path):
    rows = lines_of(wamit_file(tmp_path, out=False))
    kept = [r for r in rows if not (float(r.split()[1]) == 90.0 and float(r.split()[0]) > 10.0)]
    with pytest.raises(ValueError, match=r"no \w+ at heading 90 deg"):      # the file's own heading
        read_wamit(bad(tmp_path, kept))


def test_non_monotonic_periods_are_refused_with_the_line(tmp_path):
    rows = lines_of(wamit_file(tmp_path, out=False))
    block = 36 * 6
    swapped = rows[:block] + rows[2 * block:3 * block] + rows[block:2 * block] + rows[3 * block:]
    with pytest.raises(ValueError, match=rf"bad\.4:{2 * block + 1}: .*not monotonic"):
        read_wamit(bad(tmp_path, swapped))
    repeated = rows[:2 * block] + rows[:block]
    with pytest.raises(ValueError, match=rf"bad\.4:{2 * block + 1}: period .* comes back"):
        read_wamit(bad(tmp_path, repeated))


@pytest.mark.parametrize("column, text, reason", [
    (5, "NaN", "not finite"),
    (3, "inf", "not finite"),
    (6, "0.5x", "not a number"),
    (2, "0", "modes start at 1"),
])
def test_bad_values_are_refused_with_the_line(tmp_path, column, text, reason):
    rows = lines_of(wamit_file(tmp_path, out=False))
    fields = rows[10].split()
    fields[column] = text
    rows[10] = " ".join(fields)
    with pytest.raises(ValueError, match=rf"bad\.4:11: .*{reason}"):
        read_wamit(bad(tmp_path, rows))


def test_wrong_columns_are_refused(tmp_path):
    rows = lines_of(wamit_file(tmp_path, out=False))
    fields = rows[4].split()
    rows[4] = " ".join(fields[:6])
    with pytest.raises(ValueError, match=r"bad\.4:5: 6 fields"):
        read_wamit(bad(tmp_path, rows))
    rows = lines_of(wamit_file(tmp_path, out=False))
    f = rows[7].split()
    f[3], f[5] = f[5], f[3]                                       # MOD and RE swapped
    rows[7] = " ".join(f)
    with pytest.raises(ValueError, match=r"bad\.4:8: the modulus"):
        read_wamit(bad(tmp_path, rows))


def test_out_file_in_feet_is_refused(tmp_path):
    with pytest.raises(ValueError, match=r"vessel\.out: Gravity 32\.174: the run is not in SI units"):
        read_wamit(wamit_file(tmp_path, gravity=32.174))


def test_rotated_body_is_refused(tmp_path):
    with pytest.raises(ValueError, match=r"PHIBODY = 90"):
        read_wamit(wamit_file(tmp_path, phi=90.0))


def test_a_file_of_other_text_is_refused(tmp_path):
    path = bad(tmp_path, ["WAMIT header", "not a table"])
    with pytest.raises(ValueError, match=r"bad\.4:1: 2 fields"):
        read_wamit(path)
    path = tmp_path / "binary.4"
    path.write_bytes(b"\x89PNG\r\n\x1a\n\x00\xff")
    with pytest.raises(ValueError, match=r"binary\.4: a binary file \(PNG image\)"):
        read_wamit(path)


def test_format_from_the_extension():
    assert rao_format_of("a.csv") == "csv" and rao_format_of("b.4") == "wamit"
    assert rao_format_of("c.nc") == "capytaine" and rao_format_of("d.txt", "wamit") == "wamit"
    with pytest.raises(ValueError, match=r"d\.txt: cannot tell the format from the extension '\.txt'"):
        rao_format_of("d.txt")
