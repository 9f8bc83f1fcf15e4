"""windows.png (waiting time per month: P50 bars, P90 whiskers, per source) and campaign.png
(days to finish a campaign per start month, the same way)."""
import numpy as np

from ..analysis.windows_run import MONTHS
from .plots import _pyplot

CREDIT = "hindcast: Data from MET Norway (NORA10), CC BY 4.0"


def _bars(ax, rows_by_source, p50, p90, scale):
    names = list(rows_by_source)
    width = 0.8 / max(len(names), 1)
    x = np.arange(12)
    for k, name in enumerate(names):
        rows = rows_by_source[name]
        mid = np.array([np.nan if r[p50] is None else r[p50] * scale for r in rows])
        top = np.array([np.nan if r[p90] is None else r[p90] * scale for r in rows])
        pos = x - 0.4 + width * (k + 0.5)
        ax.bar(pos, np.nan_to_num(mid), width, color=f"C{k}", label=f"{name} (P50; whisker P90)")
        ax.errorbar(pos, np.nan_to_num(mid), yerr=[np.zeros(12), np.nan_to_num(top - mid)], fmt="none",
                    ecolor="k", capsize=2, lw=0.8)
        for p in pos[np.isnan(mid)]:
            ax.text(p, 0, "never", rotation=90, fontsize=6, ha="center", va="bottom")
    ax.set_xticks(x, MONTHS)
    ax.legend(fontsize=7, loc="upper center")


def _source_note(summary):
    h = summary["hindcast"]
    if "NORA10" in h["source"] or "nora10" in h["source"]:
        return CREDIT
    return f"hindcast: {h['source']}"


def plot_windows(summary, path):
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(9, 4.2))
    _bars(ax, {n: r["monthly"] for n, r in summary["windows"].items()}, "p50_h", "p90_h", 1 / 24)
    op = summary["operation"]
    ax.set_ylabel("waiting time for a window [days]")
    ax.set_title(f"waiting time per month, T_R = {op['t_r_h']:g} h, heading {op['heading']}; "
                 f"{summary['hindcast']['start_utc'][:4]}-{summary['hindcast']['end_utc'][:4]}", fontsize=9)
    fig.text(0.99, 0.01, _source_note(summary), fontsize=6, ha="right")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def plot_campaign(summary, path):
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(9, 4.2))
    _bars(ax, {n: r["campaign_by_start_month"] for n, r in summary["windows"].items()}, "p50_days", "p90_days", 1)
    camp, op = summary["campaign"], summary["operation"]
    ax.set_ylabel("days to finish the campaign")
    ax.set_xlabel("start month")
    ax.set_title(f"campaign of {camp['operations']} operations of T_R = {op['t_r_h']:g} h, started at 00:00 "
                 "of every day", fontsize=9)
    fig.text(0.99, 0.01, _source_note(summary), fontsize=6, ha="right")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
