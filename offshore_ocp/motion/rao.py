"""Vessel motion RAO tables: loading, axis conventions and interpolation.

A table holds, for every wave heading beta and wave frequency w, the complex motion RAO
``RAO_i = amplitude * exp(1j * phase)`` of the six DOF (surge, sway, heave in m per m of
wave amplitude; roll, pitch, yaw in rad per m). One wave component of amplitude a, random
phase e and frequency w (zero speed: encounter frequency = w) moves DOF i as

    DOF_i(t) = a |RAO_i(w, beta)| cos(w t + arg RAO_i(w, beta) + e)

while the wave elevation at the vessel origin is ``a cos(w t + e)``; this is the form of
Fossen's MSS (``waveMotionRAO``, Handbook of Marine Craft Hydrodynamics and Motion
Control, ch. 10).

Axes. Tables are stored as read, in the MSS body frame: x forward, y starboard, z down,
beta the direction of travel of the waves measured from the bow towards starboard (0
following sea, 90 waves travelling to starboard, 180 head sea). The shipped table
(``offshore_ocp/data/vessels/supply_motion_rao.csv``) was checked against its long-wave
limit: heave -> 1 with phase pi, i.e. heave positive *down* (see :func:`long_wave_check`).
The project frame (``docs/design.md``: x aft, y starboard, z up) is the MSS frame rotated
by pi about y, so surge, heave, roll and yaw change sign (:data:`MSS_TO_PROJECT`); there
the heave RAO -> 1 with the wave's phase.

Interpolation (as MSS does): the real and imaginary parts, linearly, in frequency and in
heading (periodic, the table's headings closed over 360 deg). Below the first tabulated
frequency the values of the first frequency are held (the long-wave limit is reached
there: heave 0.9998 at 0.105 rad/s); above the last frequency the RAO is 0 (waves much
shorter than the vessel; the shipped table is below 0.014 there).
"""
import csv
import io
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np

from .harmonic import DOF_NAMES

#: Sign of each DOF (surge, sway, heave, roll, pitch, yaw) from the MSS body frame
#: (x forward, y starboard, z down) to the project frame (x aft, y starboard, z up).
MSS_TO_PROJECT = np.array([-1.0, 1.0, -1.0, -1.0, 1.0, -1.0])

#: Sign of each DOF from a (x forward, y port, z up) table to the MSS frame (rotation of pi
#: about x); the heading of such a table is counter-clockwise, beta_MSS = -beta_table.
FWD_PORT_UP_TO_MSS = np.array([1.0, -1.0, -1.0, 1.0, -1.0, -1.0])

#: Sign of each DOF under the port/starboard mirror (y -> -y), used to complete a table
#: given for headings 0..180 only: RAO(360 - beta) = sign * RAO(beta).
_MIRROR = np.array([1.0, -1.0, 1.0, -1.0, 1.0, -1.0])

FRAMES = ("project", "mss")
#: the largest |RAO| a table may hold, m/m and rad/m: a moored or floating vessel's resonant
#: heave or roll is a few metres (radians) per metre of wave; a hundred is a unit or a column
#: mistaken (a WAMIT MOD of 1e300 would turn every statistic into inf)
MAX_RAO = 100.0
COLUMNS = ("heading_deg", "omega_rad_s", "dof", "amplitude", "phase_rad")


def default_rao_file():
    """Path of the shipped RAO table (MSS ``supply`` vessel, MIT licence beside it)."""
    return Path(str(resources.files("offshore_ocp") / "data" / "vessels" / "supply_motion_rao.csv"))


def _frame_signs(frame):
    if frame == "project":
        return MSS_TO_PROJECT
    if frame == "mss":
        return np.ones(6)
    raise ValueError(f"frame must be one of {FRAMES}, not {frame!r}")


@dataclass(frozen=True, eq=False)
class RaoTable:
    """Complex motion RAOs on a (heading, frequency) grid, MSS axes (x fwd, y stbd, z down).

    ``values[i, h, k]`` is the RAO of DOF i (order of :data:`DOF_NAMES`) at
    ``headings_deg[h]`` (ascending, in [0, 360)) and ``omegas[k]`` (ascending, rad/s).
    """

    headings_deg: np.ndarray
    omegas: np.ndarray
    values: np.ndarray
    source: str = ""

    def __post_init__(self):
        h, w, v = self.headings_deg, self.omegas, self.values
        if v.shape != (6, h.size, w.size):
            raise ValueError(f"values must have shape (6, {h.size}, {w.size}), not {v.shape}")
        if h.size < 2 or np.any(np.diff(h) <= 0) or h[0] < 0 or h[-1] >= 360:
            raise ValueError("headings must be at least two ascending values in [0, 360) deg")
        if w.size < 2 or np.any(np.diff(w) <= 0) or w[0] <= 0:
            raise ValueError("frequencies must be at least two ascending positive values")

    # ------------------------------------------------------------------ loading
    @classmethod
    def from_csv(cls, path, axes="mss"):
        """Read a table with columns heading_deg, omega_rad_s, dof, amplitude, phase_rad.

        ``axes="mss"`` (default): x forward, y starboard, z down, heading towards starboard
        (the MSS convention of the shipped table). ``axes="fwd-port-up"``: x forward, y port,
        z up, heading counter-clockwise (WAMIT/ShipX style); converted to MSS axes on
        reading. A table given for headings 0..180 only is completed by port/starboard
        symmetry. The long-wave heave is checked: once in MSS axes (z down) it must tend to
        -1 (phase pi); a table whose heave tends to +1 there is refused (wrong ``axes``).
        """
        path = Path(path)
        if axes not in ("mss", "fwd-port-up"):
            raise ValueError(f"axes must be 'mss' or 'fwd-port-up', not {axes!r}")
        from ..input_file import read_input_text
        text = read_input_text(path, what="RAO table")
        try:
            records = _csv_records(csv.DictReader(io.StringIO(text, newline="")), path)
        except csv.Error as err:
            raise ValueError(f"{path}: not a CSV table ({err})") from None
        return table_from_records(records, path, axes)

    # ------------------------------------------------------------ interpolation
    def __call__(self, omega, heading_deg, frame="project"):
        """Complex RAOs, shape ``(6,) + broadcast(omega, heading_deg).shape``.

        Bilinear in the real and imaginary parts; heading periodic; omega below the table
        held at the first frequency, above the last: 0. ``frame="project"`` (x aft, y
        starboard, z up) or ``"mss"`` (the table's own axes).
        """
        signs = _frame_signs(frame)
        omega, heading = np.broadcast_arrays(np.asarray(omega, dtype=float),
                                             np.asarray(heading_deg, dtype=float))
        shape = omega.shape
        omega, heading = omega.ravel(), heading.ravel()

        # heading: close the table over 360 deg and wrap the query into [h0, h0 + 360)
        h = self.headings_deg
        h_ext = np.append(h, h[0] + 360.0)
        v_ext = np.concatenate([self.values, self.values[:, :1, :]], axis=1)
        q = h[0] + np.mod(heading - h[0], 360.0)
        ih = np.clip(np.searchsorted(h_ext, q, side="right") - 1, 0, h.size - 1)
        th = (q - h_ext[ih]) / (h_ext[ih + 1] - h_ext[ih])

        # frequency: hold below the first, zero above the last
        w = self.omegas
        iw = np.clip(np.searchsorted(w, omega, side="right") - 1, 0, w.size - 2)
        tw = np.clip((omega - w[iw]) / (w[iw + 1] - w[iw]), 0.0, 1.0)
        above = omega > w[-1]

        v00 = v_ext[:, ih, iw]
        v01 = v_ext[:, ih, iw + 1]
        v10 = v_ext[:, ih + 1, iw]
        v11 = v_ext[:, ih + 1, iw + 1]
        out = ((1 - th) * ((1 - tw) * v00 + tw * v01) + th * ((1 - tw) * v10 + tw * v11))
        out[:, above] = 0.0
        out = out * signs[:, None]
        return out.reshape((6,) + shape)

    def dof(self, name, omega, heading_deg, frame="project"):
        """Complex RAO of one DOF (by name), shape of broadcast(omega, heading_deg)."""
        return self(omega, heading_deg, frame)[DOF_NAMES.index(name)]

    def at_point(self, offset_mss):
        """The table of the motion of the point ``offset_mss`` (m, MSS axes) from the table's
        reference point: translations t + theta x r, rotations unchanged (small angles)."""
        moved = point_rao(self.values, offset_mss)
        return RaoTable(self.headings_deg, self.omegas, np.concatenate([moved, self.values[3:]]),
                        source=self.source)

    def tabulated(self, frame="project"):
        """The grid values in the given frame, shape (6, headings, omegas)."""
        return self.values * _frame_signs(frame)[:, None, None]


def _csv_records(reader, path):
    """{(heading, omega, dof index): complex RAO} of the rows of an RAO CSV table."""
    missing = [c for c in COLUMNS if c not in (reader.fieldnames or ())]
    if missing:
        raise ValueError(f"{path}: missing column(s) {', '.join(missing)}; "
                         f"expected {', '.join(COLUMNS)}")
    records = {}
    for line, row in enumerate(reader, start=2):
        try:
            heading = float(row["heading_deg"]) % 360.0
            omega = float(row["omega_rad_s"])
            amp = float(row["amplitude"])
            phase = float(row["phase_rad"])
        except (TypeError, ValueError):
            raise ValueError(f"{path}:{line}: not a number in {row}") from None
        dof = (row["dof"] or "").strip().lower()
        if dof not in DOF_NAMES:
            raise ValueError(f"{path}:{line}: dof {row['dof']!r} is not one of {DOF_NAMES}")
        if not (np.isfinite(amp) and np.isfinite(phase) and np.isfinite(omega)):
            raise ValueError(f"{path}:{line}: non-finite value")
        if amp < 0 or omega <= 0:
            raise ValueError(f"{path}:{line}: amplitude must be >= 0 and omega > 0")
        key = (round(heading, 9), round(omega, 9), DOF_NAMES.index(dof))
        if key in records:
            raise ValueError(f"{path}:{line}: duplicate entry for {dof} at "
                             f"heading {heading} deg, omega {omega} rad/s")
        records[key] = amp * np.exp(1j * phase)
    return records


def point_rao(dof_rao, point):
    """Translation RAOs (3, ...) of a point r of the hull from the six DOFs' RAOs (6, ...), in
    the axes of both: t + theta x r, the first order of (10.41)'s T_D."""
    t, theta = dof_rao[:3], dof_rao[3:]
    r = np.asarray(point, dtype=float).reshape((3,) + (1,) * (dof_rao.ndim - 1))
    return t + np.cross(theta, r, axis=0)


def table_from_records(records, path, axes="mss"):
    """A checked :class:`RaoTable` from ``{(heading_deg, omega, dof index): complex RAO}`` in
    the file's ``axes`` ("mss" or "fwd-port-up"): a full grid, a 0..180 table mirrored to
    360, converted to MSS axes, its long-wave heave sign checked, every RAO finite and within
    :data:`MAX_RAO`."""
    if not records:
        raise ValueError(f"{path}: no rows: the table holds no RAO")
    _check_bound(records, path)
    headings = np.array(sorted({k[0] for k in records}))
    omegas = np.array(sorted({k[1] for k in records}))
    values = np.full((6, headings.size, omegas.size), np.nan, dtype=complex)
    hi = {h: i for i, h in enumerate(headings)}
    wi = {w: i for i, w in enumerate(omegas)}
    for (h, w, d), v in records.items():
        values[d, hi[h], wi[w]] = v
    _check_full_grid(values, headings, omegas, path)
    if headings[0] == 0.0 and headings[-1] == 180.0:      # half table: mirror it
        inner = (headings > 0) & (headings < 180)
        mirrored = values[:, inner, :][:, ::-1, :] * _MIRROR[:, None, None]
        headings = np.concatenate([headings, 360.0 - headings[inner][::-1]])
        values = np.concatenate([values, mirrored], axis=1)
    if axes == "fwd-port-up":
        values = values * FWD_PORT_UP_TO_MSS[:, None, None]
        headings = (-headings) % 360.0
        order = np.argsort(headings)
        headings, values = headings[order], values[:, order, :]
    if headings.size < 2 or omegas.size < 2:
        raise ValueError(f"{path}: the table needs at least two headings and two frequencies, not "
                         f"{headings.size} and {omegas.size}")
    table = RaoTable(headings, omegas, values, source=str(path))
    _check_heave_sign(table, path, axes)
    return table


def _check_bound(records, path):
    for (h, w, d), v in records.items():
        if not np.isfinite(v) or abs(v) > MAX_RAO:
            unit = "m/m" if d < 3 else "rad/m"
            raise ValueError(f"{path}: the {DOF_NAMES[d]} RAO {abs(v):.3g} {unit} at heading {h:g} deg, omega "
                             f"{w:.6g} rad/s is beyond any physical bound ({MAX_RAO:g} {unit}): not a motion RAO")


def _check_full_grid(values, headings, omegas, path):
    missing = np.argwhere(np.isnan(values))
    if missing.size:
        d, h, w = missing[0]
        raise ValueError(f"{path}: the table is not a full grid: no {DOF_NAMES[d]} at heading {headings[h]:g} deg, "
                         f"omega {omegas[w]:.6g} rad/s ({len(missing)} values missing; every dof needs a value "
                         f"at every heading and frequency)")


def _check_heave_sign(table, path, axes):
    """Refuse a table whose long-wave heave shows z up in MSS axes. A table whose lowest
    frequency is too high to tell passes (``ocp vessel`` reports it as unclear)."""
    check = long_wave_check(table)
    if check["heave_z"] == "up":
        raise ValueError(
            f"{path}: at the lowest frequency ({table.omegas[0]:.3g} rad/s) the heave RAO is "
            f"{check['heave_mss_mean'].real:.3f} in the axes declared ({axes!r}); with z down it "
            "should be about -1 (phase pi). Check the axes of the table "
            "(axes='mss' or 'fwd-port-up').")


def long_wave_check(table):
    """The long-wave limits of a table (its lowest frequency), as a small report.

    ``heave_z`` is ``"down"`` when the heave RAO tends to -1 (phase pi; MSS axes as
    declared, which is what the shipped table shows), ``"up"`` when it tends to +1,
    ``"unclear"`` otherwise. ``heave_project`` is the heave RAO after the conversion to
    the project frame (z up), which should be about 1 with phase about 0.
    """
    heave = table.values[DOF_NAMES.index("heave"), :, 0]
    mean = complex(np.mean(heave))
    if abs(mean + 1) < 0.1 and np.all(heave.real < -0.8):
        z = "down"
    elif abs(mean - 1) < 0.1 and np.all(heave.real > 0.8):
        z = "up"
    else:
        z = "unclear"
    project = heave * MSS_TO_PROJECT[2]
    return {
        "omega_rad_s": float(table.omegas[0]),
        "heave_mss_mean": mean,
        "heave_z": z,
        "heave_project_amplitude_range": (float(np.abs(project).min()), float(np.abs(project).max())),
        "heave_project_max_abs_phase_rad": float(np.max(np.abs(np.angle(project)))),
    }


def load_rao(rao=None, axes="mss"):
    """A :class:`RaoTable`: ``None`` gives the shipped supply vessel, a path reads that CSV,
    a table is returned as it is."""
    if isinstance(rao, RaoTable):
        return rao
    if rao is None:
        return _default_table()
    return RaoTable.from_csv(rao, axes=axes)


_DEFAULT = []


def _default_table():
    if not _DEFAULT:
        _DEFAULT.append(RaoTable.from_csv(default_rao_file()))
    return _DEFAULT[0]
