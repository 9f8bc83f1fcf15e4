"""operability.png (per controller and heading, the Hs-Tp map over the scatter diagram) and
polar.png (limiting Hs against heading, per controller and Tp group)."""
import numpy as np


def _pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def plot_map(summary, rows, diagram, path):
    plt = _pyplot()
    controllers, headings = summary["controllers"], [f"{h:g}" for h in summary["headings_deg"]]
    fig, axes = plt.subplots(len(controllers), len(headings), figsize=(3.2 * len(headings) + 1,
                                                                      2.8 * len(controllers) + 0.6),
                             squeeze=False, sharex=True, sharey=True)
    share = np.where(diagram.probability > 0, 100.0 * diagram.probability / diagram.total, np.nan)
    hs_top = max(summary["hs_m"]) * 1.1
    for i, c in enumerate(controllers):
        for j, h in enumerate(headings):
            ax = axes[i][j]
            mesh = ax.pcolormesh(diagram.tp_edges_s, diagram.hs_edges_m, share, cmap="Blues", shading="flat")
            cells = {}
            for r in rows:
                if r["controller"] == c and f"{r['heading_deg']:g}" == h:
                    key = (r["tp_s"], r["hs_m"])
                    cells[key] = cells.get(key, True) and bool(r["passed"])
            for (tp, hs), ok in cells.items():
                ax.plot(tp, hs, "o" if ok else "x", color="tab:green" if ok else "tab:red", ms=4)
            tp = summary["tp_s"]
            lim = [summary["limiting_hs_m"][c][h][f"{t:g}"] or 0.0 for t in tp]
            ax.plot(tp, lim, "-", color="k", lw=1.5, label="limiting Hs")
            ax.plot(tp, np.asarray(lim) * summary["alpha_factor"], "--", color="k", lw=1, label="x alpha")
            ax.set_title(f"{c}, heading {h} deg: {summary['workability_pct'][c][h]:.0f} %", fontsize=9)
            ax.set_xlim(min(tp) - 1, max(tp) + 1)
            ax.set_ylim(0, hs_top)
            if i == len(controllers) - 1:
                ax.set_xlabel("Tp [s]")
            if j == 0:
                ax.set_ylabel("Hs [m]")
    axes[0][0].legend(loc="upper left", fontsize=7)
    fig.colorbar(mesh, ax=axes, shrink=0.6, label="share of the year [%]")
    fig.suptitle(f"{summary['device']}: pass (o) / fail (x) cells, limiting Hs over the scatter diagram",
                 fontsize=10)
    fig.savefig(path, dpi=100)
    plt.close(fig)


def tp_groups(tp_s, n=3):
    """The Tp values split into up to ``n`` consecutive groups of about equal size."""
    return [list(g) for g in np.array_split(np.asarray(tp_s, float), min(n, len(tp_s))) if len(g)]


def plot_polar(summary, path):
    plt = _pyplot()
    fig = plt.figure(figsize=(6.5, 6))
    ax = fig.add_subplot(projection="polar")
    headings = np.asarray(summary["headings_deg"], float)
    order = np.argsort(headings)
    styles = ["-", "--", ":", "-."]
    for i, c in enumerate(summary["controllers"]):
        for k, group in enumerate(tp_groups(summary["tp_s"])):
            lim = [min(summary["limiting_hs_m"][c][f"{h:g}"][f"{t:g}"] or 0.0 for t in group) for h in headings]
            ax.plot(np.radians(headings[order]), np.asarray(lim)[order], styles[k % 4], color=f"C{i}", marker="o",
                    ms=3, label=f"{c}, Tp {group[0]:g}-{group[-1]:g} s")
    ax.set_theta_zero_location("N")
    ax.set_title("limiting Hs [m] against relative wave heading (180 = head seas)", fontsize=9)
    ax.legend(loc="lower left", bbox_to_anchor=(-0.15, -0.15), fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
