"""vessel.png: the RAO table (amplitude and phase against period, per DOF, a line per heading)
and, with a sea, the motion spectra of the DOFs and the device's points."""
import math

import numpy as np

from ..motion.harmonic import DOF_NAMES
from .vessel_response import AXES, omega_grid, response_spectra

UNITS = ("m/m", "m/m", "m/m", "deg/m", "deg/m", "deg/m")
PERIOD_SHOWN_S = 30.0       # past it every RAO is at its long-wave limit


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
    fig.suptitle(f"RAOs: {view.rao.source}", fontsize=10)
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
    for i, name in enumerate(DOF_NAMES):
        scale = math.degrees(1.0) ** 2 if i > 2 else 1.0
        row[i].plot(omega, scale * dofs[i], color="k", lw=1.2, label=name)
        if i == 2:
            for pname, p in points.items():
                row[i].plot(omega, p[AXES.index("z")], lw=1.0, label=f"{pname} z")
        row[i].set_xlabel("omega, rad/s")
        row[i].set_ylabel("spectrum, " + ("deg^2 s" if i > 2 else "m^2 s"))
        row[i].legend(fontsize=7)
    s = view.sea
    row[0].set_title(f"sea: Hs {s.hs:g} m, Tp {s.tp:g} s, heading {s.heading_deg:g} deg", fontsize=9)
