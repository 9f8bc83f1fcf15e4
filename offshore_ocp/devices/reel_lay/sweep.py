"""``ocp sweep`` for a reel-lay file: passive vs active over a grid of seas (Fig. 10.38).

Every (amplitude, period) of the file's ``sweep`` block is run with the passive brake and
with the active drive (the file's controller and its knowledge errors); each mode is one
compiled loop evaluated for all cases at once. The four surfaces are the document's
a) delta omega_E active, b) delta omega_E passive, c) delta U_F active, d) delta U_F passive.
"""
import time

import numpy as np

FIGURES = ("delta_omega_E_pct", "delta_U_F_kN", "peak_power_kW", "peak_moment_kNm",
           "time_at_limits_s", "tension_rms_deviation_kN")


def sweep(cfg, lay=None):
    """(table, plot callable): the figures per mode as amplitude x period grids; ``lay``
    (default: built from the file) the reel and pipeline to run."""
    from .problem import knowledge_from_config, lay_from_config, loop_from_config
    start = time.perf_counter()
    lay = lay or lay_from_config(cfg)
    loop = loop_from_config(cfg, lay)
    A, T = list(cfg.sweep.amplitudes_deg), list(cfg.sweep.periods_s)
    cases = [(a, t) for a in A for t in T]
    setup = time.perf_counter() - start
    table = {"amplitudes_deg": A, "periods_s": T, "cases": len(cases)}
    run_start = time.perf_counter()
    for mode, knowledge in (("passive", None), ("active", knowledge_from_config(cfg))):
        runs = loop.run(mode, cases, knowledge)
        table[mode] = {f: np.array([r.metrics[f] for r in runs]).reshape(len(A), len(T)).tolist()
                       for f in FIGURES}
    run_time = time.perf_counter() - run_start
    ratio = np.array(table["passive"]["delta_U_F_kN"]) / np.array(table["active"]["delta_U_F_kN"])
    table["force_reduction"] = ratio.tolist()
    table["cases_below_3x"] = [[a, t] for (a, t), r in zip(cases, ratio.ravel()) if r < 3.0]
    table["timing"] = {"setup_s": setup, "build_s": loop.build_time, "runs_s": run_time,
                       "total_s": time.perf_counter() - start, "runs": 2 * len(cases),
                       "threads": loop.threads, "horizon_s": loop.t_end}
    table["reading"], table["brake"] = lay.limits.reading, lay.reel.brake
    table["knowledge"] = knowledge_from_config(cfg).describe()
    return table, (lambda path: plot_sweep(table, path))


def format_sweep(table):
    A, T = table["amplitudes_deg"], table["periods_s"]
    lines = [f"{table['cases']} seas x passive/active in {table['timing']['total_s']:.2f} s "
             f"(runs {table['timing']['runs_s']:.2f} s)",
             "delta U_F [kN] passive / active (x reduction); rows A [deg], columns T [s] " +
             " ".join(f"{t:g}" for t in T)]
    for i, a in enumerate(A):
        cells = [f"{table['passive']['delta_U_F_kN'][i][j]:6.0f}/{table['active']['delta_U_F_kN'][i][j]:5.0f}"
                 f" ({table['force_reduction'][i][j]:4.1f}x)" for j in range(len(T))]
        lines.append(f"  A = {a:g}: " + "  ".join(cells))
    lines.append(f"cases below the 3x claim: {table['cases_below_3x'] or 'none'}")
    return "\n".join(lines)


def plot_sweep(table, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    A, T = np.meshgrid(table["amplitudes_deg"], table["periods_s"], indexing="ij")
    panels = (("active", "delta_omega_E_pct", "a) delta omega_E, active [%]"),
              ("passive", "delta_omega_E_pct", "b) delta omega_E, passive [%]"),
              ("active", "delta_U_F_kN", "c) delta U_F, active [kN]"),
              ("passive", "delta_U_F_kN", "d) delta U_F, passive [kN]"))
    fig = plt.figure(figsize=(11, 9))
    for k, (mode, key, title) in enumerate(panels):
        ax = fig.add_subplot(2, 2, k + 1, projection="3d")
        ax.plot_surface(T, A, np.array(table[mode][key]), cmap="viridis", edgecolor="k", lw=0.3)
        ax.set_xlabel("T [s]")
        ax.set_ylabel("A [deg]")
        ax.set_title(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
