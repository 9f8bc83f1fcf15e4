"""vessel.png: the RAO table (amplitude and phase against period, per DOF, a line per heading)
and, with a sea, the motion spectra of the DOFs and the device's points."""
import math
from pathlib import Path

import numpy as np

from ..motion.harmonic import DOF_NAMES
from ..motion.rao import default_rao_file
from .vessel_response import AXES, omega_grid, response_spectra

UNITS = ("m/m", "m/m", "m/m", "deg/m", "deg/m", "deg/m")
PERIOD_SHOWN_S = 30.0       # past it every RAO is at its long-wave limit
#: a DOF whose spectrum peaks below this share of the largest DOF's (SI units: m^2 s, rad^2 s)
#: is the rounding noise of a response the sea does not excite (sway, roll and yaw in head
#: seas: about 1e-14 of the heave), drawn as zero rather than at its own scale
NOISE_FLOOR = 1e-9


def table_name(table):
    """The RAO table as the figure names it: the shipped one by that name, others by their source."""
    try:
        shipped = Path(table.source).resolve() == default_rao_file().resolve()
    except (OSError, ValueError):
        shipped = False
    return "the shipped table (MSS supply vessel)" if shipped else table.source


def noise_dofs(dofs):
    """Which DOFs' spectra (6, n) are below :data:`NOISE_FLOOR` of the largest."""
    peak = np.abs(dofs).max(axis=1)
    return peak < NOISE_FLOOR * peak.max()


def _pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def plot_vessel(view, path):
    plt = _pyplot()
    rows = 3 if view.sea is not None else 2
    fig, axes = plt.subplots(rows, 6, figsize=(20, 3.0 * rows + 0.8), squeeze=False)
    _plot_table(plt, axes, view.rao)
    if view.sea is not None:
        _plot_spectra(axes[2], view)
    fig.suptitle(f"RAOs: {table_name(view.rao)}", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def _plot_table(plt, axes, table):
    """A line per heading in 0..180 deg (the other side mirrors it on a symmetric hull)."""
    values = table.tabulated("project")
    period = 2.0 * math.pi / table.omegas
    keep = np.flatnonzero(table.headings_deg <= 180.0)
    colours = plt.get_cmap("viridis")(np.linspace(0.0, 1.0, max(keep.size, 2)))
    for i, name in enumerate(DOF_NAMES):
        scale = math.degrees(1.0) if i > 2 else 1.0
        small = 0.01 * np.abs(values[i]).max()            # a phase of nearly nothing is noise: not drawn
        for c, h in zip(colours, keep):
            label = f"{table.headings_deg[h]:g}" if i == 0 else None
            amplitude = np.abs(values[i, h])
            axes[0][i].plot(period, scale * amplitude, color=c, lw=0.9, label=label)
            phase = np.where(amplitude > small, np.degrees(np.angle(values[i, h])), np.nan)
            axes[1][i].plot(period, phase, color=c, lw=0.9)
        for row in (0, 1):
            axes[row][i].set_xlim(0.0, min(period.max(), PERIOD_SHOWN_S))
        axes[0][i].set_title(name)
        axes[0][i].set_ylabel(f"amplitude, {UNITS[i]}")
        axes[1][i].set_ylabel("phase, deg")
        axes[1][i].set_xlabel("period, s")
        axes[1][i].set_ylim(-185, 185)
    axes[0][0].legend(title="heading, deg", fontsize=6, title_fontsize=7, ncol=2)


def _plot_spectra(row, view):
    omega = omega_grid(view)
    wave, dofs, points = response_spectra(view, omega)
    noise = noise_dofs(dofs)
    for i, name in enumerate(DOF_NAMES):
        scale = math.degrees(1.0) ** 2 if i > 2 else 1.0
        if noise[i]:
            row[i].plot(omega, np.zeros_like(omega), color="k", lw=1.2,
                        label=f"{name}: 0 (below {NOISE_FLOOR:g} of the largest DOF, rounding noise)")
        else:
            row[i].plot(omega, scale * dofs[i], color="k", lw=1.2, label=name)
        if i == 2:
            for pname, p in points.items():
                row[i].plot(omega, p[AXES.index("z")], lw=1.0, label=f"{pname} z")
        row[i].set_xlabel("omega, rad/s")
        row[i].set_ylabel("spectrum, " + ("deg^2 s" if i > 2 else "m^2 s"))
        row[i].legend(fontsize=7)
    s = view.sea
    row[0].set_title(f"sea: Hs {s.hs:g} m, Tp {s.tp:g} s, heading {s.heading_deg:g} deg", fontsize=9)
