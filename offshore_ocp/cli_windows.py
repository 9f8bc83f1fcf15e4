"""``ocp windows FILE``: weather windows, waiting times and campaigns on a hindcast, from the
limiting Hs of a finished operability study (``--study DIR``) or a fixed limit."""
from pathlib import Path

OUTPUTS = ("windows.json", "windows.csv", "windows.png", "campaign.png", "report.html")


def _config(path, load, input_error):
    from .io.config import ConfigError, load_windows_file
    try:
        cfg = load_windows_file(path)
    except ConfigError as err:
        raise input_error(str(err)) from None
    cfg = cfg if cfg is not None else load(path)
    if cfg.windows is None:
        raise input_error(f"{path}: windows: ocp windows needs this block (see docs/windows.md)")
    return cfg


def _hindcast(cfg, path, input_error):
    from .analysis.hindcast import HindcastError, read_hindcast
    file = cfg.windows.hindcast.file
    if file is not None:
        file = Path(file) if Path(file).is_absolute() else Path(path).parent / file
        if not file.exists():
            raise input_error(f"{path}: windows.hindcast.file: no such file {file}")
    try:
        series = read_hindcast(file)
    except HindcastError as err:
        raise input_error(f"{path}: windows.hindcast.file: {err}") from None
    if cfg.windows.heading == "geographic" and series.direction_deg is None:
        raise input_error(f"{path}: windows.heading: geographic needs the wave direction, and {series.source} "
                          "has none")
    return series


def _study(args, cfg, input_error, run_operability):
    """(StudyTable, summary, how it was matched, folder) of the study, or Nones for a fixed limit."""
    from .analysis.window_limits import StudyTable
    from .io.study_folder import StudyError, read_study
    if cfg.windows.limit is not None:
        return None, None, None, None
    if getattr(cfg, "operability", None) is None:
        raise input_error(f"{args.file}: operability: ocp windows reads the limits of this block's study "
                          "(or give windows.limit)")
    folder = Path(args.study) if args.study else Path("results") / (Path(args.file).stem + "_operability")
    if args.run_study and not (folder / "operability.json").is_file():
        run_operability(folder)
    try:
        summary, matched = read_study(folder, cfg, args.file)
    except StudyError as err:
        raise input_error(str(err)) from None
    return StudyTable.from_summary(summary), summary, matched, folder


def _check_baseline(cfg, path, names, input_error):
    baseline = cfg.windows.campaign.baseline
    if baseline is not None and baseline not in names:
        raise input_error(f"{path}: windows.campaign.baseline: {baseline!r} is not one of {', '.join(names)}")


def run_windows_verb(args, load, input_error, output_folder, check_finite, run_operability):
    from .analysis.windows_run import csv_rows, format_summary, run_windows
    from .io.operability_files import write_cases_csv
    from .io.results import AtomicOutput, provenance, write_json
    from .operability.windows_plots import plot_campaign, plot_windows
    from .operability.windows_report import write_report

    cfg = _config(args.file, load, input_error)
    out = output_folder(args, "windows", Path("results") / (Path(args.file).stem + "_windows"))
    series = _hindcast(cfg, args.file, input_error)
    table, study, matched, folder = _study(args, cfg, input_error, run_operability)
    _check_baseline(cfg, args.file, table.controllers if table is not None else ("fixed",), input_error)
    _, summary = run_windows(cfg.windows, series, table)
    summary.update({"provenance": provenance(args.file), "problem": cfg.model_dump(mode="json")})
    if study is not None:
        summary["study"] = {"folder": str(folder), "match": matched,
                            "problem_sha256": study["provenance"].get("problem_sha256"),
                            "created_utc": study["provenance"].get("created_utc")}
    print(format_summary(summary))
    check_finite(args.file, {"windows.json": summary})
    with AtomicOutput(out) as tmp:
        write_json(tmp / "windows.json", summary)
        write_cases_csv(tmp / "windows.csv", csv_rows(summary))
        if not args.no_plot:
            plot_windows(summary, tmp / "windows.png")
            plot_campaign(summary, tmp / "campaign.png")
            write_report(tmp / "report.html", summary, study, folder, tmp)
    print(f"wrote {out}/")
