"""report.html: one self-contained page a planner can send, for an operability study and its
weather windows: the set-up, the criteria, the Hs-Tp maps, the workability and waiting-time
tables and the provenance. Figures are embedded as data URIs with their pixel size; the page
has no script and loads nothing from anywhere."""
import base64
import html
import json
import struct
from pathlib import Path

from ..analysis.windows_run import MONTHS

STYLE = """body{font-family:sans-serif;max-width:1100px;margin:1em auto;padding:0 1em;color:#222}
table{border-collapse:collapse;margin:.5em 0 1em;font-size:.85em}td,th{border:1px solid #bbb;padding:2px 6px;
text-align:right}th{background:#eee}td:first-child,th:first-child{text-align:left}img{max-width:100%;height:auto}
.note{font-size:.8em;color:#555}pre{font-size:.75em;background:#f6f6f6;padding:.5em;overflow-x:auto}"""


def _e(value):
    return html.escape(str(value))


def png_size(data):
    """(width, height) of PNG bytes (the IHDR chunk)."""
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("not a PNG image")
    return struct.unpack(">II", data[16:24])


def _figure(path, caption):
    data = Path(path).read_bytes()
    w, h = png_size(data)
    src = "data:image/png;base64," + base64.b64encode(data).decode()
    return (f'<figure><img src="{src}" width="{w}" height="{h}" alt="{_e(caption)}">'
            f"<figcaption class=note>{_e(caption)}</figcaption></figure>")


def _table(header, rows):
    head = "".join(f"<th>{_e(h)}</th>" for h in header)
    body = "".join("<tr>" + "".join(f"<td>{_e(c)}</td>" for c in r) + "</tr>" for r in rows)
    return f"<table><tr>{head}</tr>{body}</table>"


def _num(value, fmt="{:.1f}", none="-"):
    return none if value is None else fmt.format(value)


def _study_sections(study, folder):
    parts = ["<h2>Set-up</h2>", _table(["key", "value"], [
        ["device", study["device"]], ["controllers", ", ".join(study["controllers"])],
        ["Hs grid [m]", ", ".join(f"{v:g}" for v in study["hs_m"])],
        ["Tp grid [s]", ", ".join(f"{v:g}" for v in study["tp_s"])],
        ["relative headings [deg] (180: head seas)", ", ".join(f"{v:g}" for v in study["headings_deg"])],
        ["seeds", ", ".join(str(v) for v in study["seeds"])], ["realisation [s]", f"{study['duration_s']:g}"],
        ["search", study["search"]], ["alpha (workability)", f"{study['alpha_factor']:g}"]])]
    parts += ["<h2>Criteria</h2><p>A case passes when every statistic is within its bounds; a cell when all "
              "its realisations pass.</p>",
              _table(["statistic", "min", "max"], [[k, _num(c.get("min"), "{:g}"), _num(c.get("max"), "{:g}")]
                                                  for k, c in study["criteria"].items()])]
    parts.append("<h2>Limiting Hs [m]</h2>")
    for c, by_h in study["limiting_hs_m"].items():
        tps = list(next(iter(by_h.values())))
        parts.append(f"<h3>{_e(c)}</h3>" + _table(["heading [deg] \\ Tp [s]", *tps],
                                                   [[h, *(_num(v, "{:g}") for v in row.values())]
                                                    for h, row in by_h.items()]))
    for name, caption in (("operability.png", "Hs-Tp maps: pass (o) / fail (x) cells and the limiting Hs over "
                                              "the scatter diagram"),
                          ("polar.png", "limiting Hs against the relative heading")):
        if folder is not None and (Path(folder) / name).is_file():
            parts.append(_figure(Path(folder) / name, caption))
    heads = [k for k in next(iter(study["workability_pct"].values()))]
    parts += ["<h2>Workability on the scatter diagram [%]</h2>",
              _table(["controller", *heads], [[c, *(f"{v:.1f}" for v in row.values())]
                                              for c, row in study["workability_pct"].items()])]
    return parts


def _window_sections(summary, figures):
    op, camp = summary["operation"], summary["campaign"]
    parts = ["<h2>Weather windows</h2>",
             f"<p>Operation: T_POP {op['t_pop_h']:g} h, T_C {op['t_c_h']:g} h, T_R {op['t_r_h']:g} h "
             f"({op['steps']} steps of {summary['hindcast']['step_h']:g} h); alpha {_e(json.dumps(op['alpha']))}; "
             f"heading {_e(op['heading'])}{'' if op['heading_deg'] is None else ' ' + format(op['heading_deg'], 'g')}; "
             f"limit: {_e(summary['limit'])}.</p>",
             _table(["term", "definition"], [[k, v] for k, v in summary["definitions"].items()])]
    for name, caption in figures:
        parts.append(_figure(name, caption))
    for source, res in summary["windows"].items():
        rows = [[MONTHS[w["month"] - 1], _num(w["mean_h"] and w["mean_h"] / 24, "{:.2f}"),
                 _num(w["p10_h"] and w["p10_h"] / 24, "{:.2f}"), _num(w["p50_h"] and w["p50_h"] / 24, "{:.2f}"),
                 _num(w["p90_h"] and w["p90_h"] / 24, "{:.2f}"), f"{100 * w['start_probability']:.1f}",
                 _num(c["p50_days"]), _num(c["p90_days"])]
                for w, c in zip(res["monthly"], res["campaign_by_start_month"])]
        parts.append(f"<h3>{_e(source)}: workable {100 * res['workable_share']:.1f} % of the steps</h3>" + _table(
            ["month", "mean W [d]", "P10 W [d]", "P50 W [d]", "P90 W [d]", "start possible [%]",
             f"campaign of {camp['operations']} P50 [d]", "P90 [d]"], rows))
    for source, rows in camp["days_saved_against_baseline"].items():
        parts.append(f"<h3>{_e(source)} against {_e(camp['baseline'])}: days saved per start month</h3>" + _table(
            ["", *MONTHS], [["P50", *(_num(r["p50_days"]) for r in rows)],
                            ["P90", *(_num(r["p90_days"]) for r in rows)]]))
    return parts


def write_report(path, summary, study, folder, figures_dir):
    """Write report.html for ``summary`` (windows.json's content) and ``study`` (operability.json's, or None)."""
    title = summary["problem"].get("name") or Path(summary["provenance"].get("problem_file", "")).stem
    figures = [(Path(figures_dir) / "windows.png", "waiting time per month (P50 bars, P90 whiskers)"),
               (Path(figures_dir) / "campaign.png", "days to finish the campaign per start month")]
    parts = [f"<h1>{_e(title)}</h1>"]
    if study is not None:
        parts += _study_sections(study, folder)
    parts += _window_sections(summary, figures)
    h = summary["hindcast"]
    parts += ["<h2>Provenance</h2>",
              f"<p class=note>Hindcast {_e(h['source'])} (sha256 {_e(h['sha256'])}), {_e(h['start_utc'])} to "
              f"{_e(h['end_utc'])}, every {h['step_h']:g} h. The shipped series: Data from MET Norway (NORA10 "
              "hindcast), CC BY 4.0, as distributed with metocean-stats 1.2.0 (MIT).</p>",
              "<pre>" + _e(json.dumps({"windows": summary["provenance"], "study": summary.get("study")}, indent=1))
              + "</pre>"]
    page = (f'<!DOCTYPE html><html lang="en"><head><meta charset="utf-8"><title>{_e(title)}</title>'
            f"<style>{STYLE}</style></head><body>{''.join(parts)}</body></html>\n")
    Path(path).write_text(page, encoding="utf-8")
