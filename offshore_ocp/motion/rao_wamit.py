"""WAMIT motion RAOs: the ``.4`` output file, read into a :class:`RaoTable` and written from one.

A ``.4`` line is ``PER BETA I MOD PHA RE IM``: the wave period (s), the heading (deg), the mode
(1..6 surge, sway, heave, roll, pitch, yaw; higher modes are generalised modes, skipped) and the
non-dimensional response Xi_i / A (translations) or Xi_i L / A (rotations, L = ULEN), as modulus,
phase (deg) and real and imaginary parts (WAMIT v7 manual, section 4.7). Rows with PER <= 0 are
WAMIT's zero and infinite periods, skipped.

Conventions, converted on reading:

- WAMIT's motion is Re(Xi e^{i w t}) for a wave elevation Re(A e^{i w t}) at the origin, the
  phase a lead: the MSS form a |RAO| cos(w t + arg RAO + e) of :mod:`.rao` with the same phase;
- axes x forward, y port, z up, BETA the direction the waves travel to, counter-clockwise from
  +x (180 head sea): :data:`~.rao.FWD_PORT_UP_TO_MSS` and beta_MSS = -BETA;
- the RAOs are about the body origin (XBODY, YBODY, ZBODY in WAMIT's global frame, z = 0 at the
  free surface), which a companion ``.out`` file states with ULEN and g.
"""
import math
import re
from pathlib import Path

import numpy as np

from .rao import FWD_PORT_UP_TO_MSS, table_from_records

#: g in a WAMIT .out file of a run in SI units lies here; 32.174 (ft/s^2) means feet.
SI_GRAVITY = (9.7, 9.9)

_NUMBER = r"[-+]?\d*\.?\d+(?:[eEdD][-+]?\d+)?"


def read_wamit(path, ulen=None):
    """(table in MSS axes about the body origin, body origin (x fwd, y port, z up) or None).

    ``ulen`` None: from the companion ``.out`` file (same name), else 1.
    """
    path = Path(path)
    header = read_wamit_out(path.with_suffix(".out"))
    if ulen is None:
        ulen = header["ulen"] if header else 1.0
    records = _records(path, ulen)
    return table_from_records(records, path, axes="fwd-port-up"), (header or {}).get("body_origin")


def _records(path, ulen):
    """{(heading, omega, dof): complex RAO} in WAMIT's axes, per metre of wave amplitude."""
    records, periods = {}, []
    text = _text(path)
    for line_no, line in enumerate(text.splitlines(), start=1):
        fields = line.split()
        if not fields:
            continue
        per, beta, mode, value = _parse_line(fields, path, line_no)
        if per <= 0 or mode > 6:
            continue
        if not periods or periods[-1] != per:
            _check_period_order(periods, per, path, line_no)
            periods.append(per)
        key = (round(beta % 360.0, 9), round(2.0 * math.pi / per, 9), mode - 1)
        if key in records:
            raise ValueError(f"{path}:{line_no}: a second value for mode {mode} at period {per:g} s, "
                             f"heading {beta:g} deg")
        records[key] = value / (ulen if mode > 3 else 1.0)
    if not records:
        raise ValueError(f"{path}: no motion RAO lines (PER BETA I MOD PHA RE IM) with a positive period")
    return records


def _text(path):
    """The file's text, through the reader of every input file (a regular UTF-8 file of at
    most :data:`~offshore_ocp.input_file.TABLE_BYTES`)."""
    from ..input_file import read_input_text
    return read_input_text(path, what="WAMIT file")


def _parse_line(fields, path, line_no):
    if len(fields) != 7:
        raise ValueError(f"{path}:{line_no}: {len(fields)} fields, a WAMIT .4 line has 7 "
                         "(PER BETA I MOD PHA RE IM)")
    try:
        per, beta, mod, pha, re_, im = (float(fields[k].replace("D", "E")) for k in (0, 1, 3, 4, 5, 6))
        mode = int(fields[2])
    except ValueError:
        raise ValueError(f"{path}:{line_no}: not a number in {' '.join(fields)!r}") from None
    if not all(math.isfinite(v) for v in (per, beta, mod, pha, re_, im)):
        raise ValueError(f"{path}:{line_no}: a value is not finite (NaN or inf)")
    if mode < 1:
        raise ValueError(f"{path}:{line_no}: mode {mode}: WAMIT's modes start at 1")
    value = complex(re_, im)
    if abs(abs(value) - mod) > 1e-3 * max(mod, 1e-6) + 1e-6:
        raise ValueError(f"{path}:{line_no}: the modulus {mod:g} is not |RE + i IM| = {abs(value):g}; "
                         "the columns are not PER BETA I MOD PHA RE IM")
    return per, beta, mode, value


def _check_period_order(periods, per, path, line_no):
    """WAMIT writes the periods in the order of its input; a table must be monotonic."""
    if per in periods:
        raise ValueError(f"{path}:{line_no}: period {per:g} s comes back after other periods: the "
                         "periods are not monotonic")
    if len(periods) >= 2 and (per - periods[-1]) * (periods[-1] - periods[-2]) < 0:
        raise ValueError(f"{path}:{line_no}: period {per:g} s after {periods[-2]:g} and {periods[-1]:g} s: "
                         "the periods are not monotonic")


def read_wamit_out(path):
    """ULEN, g and the body origin from a WAMIT ``.out`` file, or None if there is none.

    A run in feet (g = 32.174) is refused: the table would be in feet per foot and the
    rotations per foot.
    """
    path = Path(path)
    if not path.is_file():
        return None
    text = _text(path)
    ulen = _value(text, r"Length scale:\s*(?:ULEN\s*=\s*)?")
    gravity = _value(text, r"Gravity:\s*")
    if ulen is None or gravity is None:
        raise ValueError(f"{path}: no 'Gravity:' and 'Length scale:' lines: not a WAMIT .out file")
    if not SI_GRAVITY[0] <= gravity <= SI_GRAVITY[1]:
        raise ValueError(f"{path}: Gravity {gravity:g}: the run is not in SI units (metres); rerun WAMIT "
                         "in metres or convert the file")
    if not ulen > 0:
        raise ValueError(f"{path}: Length scale {ulen:g}: ULEN must be positive")
    origin = tuple(_value(text, rf"{axis}BODY\s*=\s*") for axis in "XYZ")
    phi = _value(text, r"PHIBODY\s*=\s*")
    if phi not in (None, 0.0):
        raise ValueError(f"{path}: PHIBODY = {phi:g} deg: only a body whose axes are the global ones "
                         "(PHIBODY = 0) is read")
    return {"ulen": ulen, "gravity": gravity, "body_origin": None if None in origin else origin}


def _value(text, prefix):
    match = re.search(prefix + f"({_NUMBER})", text)
    return None if match is None else float(match.group(1).replace("D", "E"))


def write_wamit(table, path, ulen=1.0):
    """Write ``table`` as a WAMIT ``.4`` file, in WAMIT's axes and non-dimensional form.

    The periods ascend, each with every heading and the six modes, with 16 significant
    digits (WAMIT's own files have 7) so that a file read back is the table to rounding.
    """
    values = table.values * FWD_PORT_UP_TO_MSS[:, None, None]     # the signs are their own inverse
    beta = (-table.headings_deg) % 360.0
    order = np.argsort(beta)
    lines = []
    for k in np.argsort(2.0 * math.pi / table.omegas):
        per = 2.0 * math.pi / table.omegas[k]
        for h in order:
            for i in range(6):
                xi = values[i, h, k] * (ulen if i > 2 else 1.0)
                lines.append(f"{per:24.16E}{beta[h]:24.16E}{i + 1:6d}{abs(xi):24.16E}"
                             f"{math.degrees(np.angle(xi)):24.16E}{xi.real:24.16E}{xi.imag:24.16E}")
    Path(path).write_text("\n".join(lines) + "\n", encoding="utf-8")

