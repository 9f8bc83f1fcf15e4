"""``ocp vessel FILE``: the file's RAO table and, with a sea, the motion of the vessel and the
device's points; writes vessel.png and vessel.json."""
import math
from pathlib import Path

ANGLES = ("roll", "pitch", "yaw")


def _sea(args, cfg_sea, input_error):
    """The sea of ``--hs/--tp/--heading-deg``, else the file's (None if it has none)."""
    if args.hs is None and args.tp is None:
        if args.heading_deg is not None:
            raise input_error("--heading-deg: needs --hs and --tp")
        return cfg_sea
    if args.hs is None or args.tp is None:
        raise input_error("--hs and --tp: give both")
    from pydantic import ValidationError

    from .schema.common import SeaStateConfig
    keys = {"hs": args.hs, "tp": args.tp, "seed": 0}
    if args.heading_deg is not None:
        keys["heading_deg"] = args.heading_deg
    try:
        return SeaStateConfig(**keys)
    except ValidationError as err:
        e = err.errors()[0]
        flag = {"hs": "--hs", "tp": "--tp", "heading_deg": "--heading-deg"}.get(str(e["loc"][0]), "--hs")
        raise input_error(f"{flag}: {e['msg']}") from None


def summary_of(view):
    from .analysis.vessel_response import sea_statistics, table_summary
    out = {"rao": table_summary(view.rao), "points": {k: list(v) for k, v in view.points.items()},
           "sea": None if view.sea is None else view.sea.model_dump(mode="json"), "statistics": None}
    if view.sea is not None:
        stats = sea_statistics(view)
        for name in ANGLES:
            d = stats["dofs"][name]
            d["significant_amplitude_deg"] = math.degrees(d["significant_amplitude"])
        out["statistics"] = stats
    return out


def format_summary(summary):
    r = summary["rao"]
    lines = [f"RAO table: {r['source']} ({r['headings']} headings, {r['frequencies']} frequencies, "
             f"{r['omega_range_rad_s'][0]:.3g}..{r['omega_range_rad_s'][1]:.3g} rad/s; long-wave heave "
             f"z {r['long_wave_heave_z']})"]
    stats = summary["statistics"]
    if stats is None:
        lines.append("no sea state: RAOs only (give --hs and --tp for the motions)")
        return "\n".join(lines)
    s = summary["sea"]
    lines.append(f"sea: Hs {s['hs']:g} m, Tp {s['tp']:g} s, heading {s['heading_deg']:g} deg; "
                 "significant amplitude (2 sqrt m0), zero-crossing period")
    for name, d in stats["dofs"].items():
        amp = (f"{d['significant_amplitude_deg']:8.3f} deg" if name in ANGLES
               else f"{d['significant_amplitude']:8.3f} m  ")
        lines.append(f"  {name:<6} {amp}  Tz {_period(d)}")
    for point, axes in stats["points"].items():
        for axis, d in axes.items():
            lines.append(f"  {point} {axis}: {d['significant_amplitude']:8.3f} m    Tz {_period(d)}")
    return "\n".join(lines)


def _period(d):
    t = d["zero_crossing_period_s"]
    return "-" if t is None else f"{t:.2f} s"


def run_vessel(args, load, device_offering, input_error, output_folder, write_outputs):
    from .analysis.vessel_plot import plot_vessel
    from .io.results import provenance
    cfg = load(args.file)
    device = device_offering(cfg, args.file, "vessel", "vessel view").module("vessel")
    out = output_folder(args, "vessel", Path("results") / (Path(args.file).stem + "_vessel"))
    sea = _sea(args, getattr(getattr(cfg, "vessel", None), "sea_state", None), input_error)
    try:
        view = device.view(cfg, sea)
        if view.sea is not None:
            from .analysis.vessel_response import check_sea_band, sea_parts
            check_sea_band(view.rao, sea_parts(view.sea))
    except ValueError as err:
        raise input_error(f"{args.file}: {err}") from None
    summary = summary_of(view)
    summary.update({"provenance": provenance(args.file), "problem": cfg.model_dump(mode="json")})
    print(format_summary(summary))
    write_outputs(args, out, {"vessel.json": summary}, {}, ("vessel.png", lambda path: plot_vessel(view, path)))
