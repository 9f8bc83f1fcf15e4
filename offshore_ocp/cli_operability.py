"""``ocp operability FILE``: the study of the file's ``operability`` block, its files and plots."""
import os
import sys
from pathlib import Path

OUTPUTS = ("cases.csv", "operability.json", "operability.png", "polar.png", "cases.jsonl")


def _output_folder(args, input_error):
    """The study's folder (also the store of finished cases, so it is made at the start)."""
    from .io.output_folder import output_folder
    try:
        out = output_folder(args.out, Path("results") / (Path(args.file).stem + "_operability"), OUTPUTS,
                            problem_file=args.file)
    except ValueError as err:
        raise input_error(str(err)) from None
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise input_error(f"--out {out}: cannot create the folder ({err.strerror})") from None
    if not os.access(out, os.W_OK | os.X_OK):
        raise input_error(f"--out {out}: not writable")
    return out


def _diagram(cfg, path, input_error):
    from .io.operability_files import scatter_path
    from .operability.scatter import read_scatter
    file = scatter_path(cfg, path)
    if file is not None and not file.is_file():
        raise input_error(f"{path}: operability.scatter.file: no such file {file}")
    try:
        return read_scatter(file)
    except (ValueError, OSError) as err:
        raise input_error(f"{path}: operability.scatter.file: {err}") from None


def _vessel_table(cfg, path, device, input_error):
    """Read (or, for a hull, compute and cache) the RAO table once here, before the workers
    start: a bad file is refused at once, and a hull is not computed by every worker."""
    if device.offers("vessel"):
        try:
            device.module("vessel").view(cfg)
        except ValueError as err:
            raise input_error(f"{path}: {err}") from None


def _executor(args, input_error):
    from .operability.executors import DaskExecutor, SerialExecutor
    if args.scheduler and args.workers is not None:
        raise input_error("--workers and --scheduler: give one (the cluster has its own workers)")
    if args.workers is not None and args.workers < 0:
        raise input_error(f"--workers {args.workers}: must be >= 0 (0: in this process)")
    if args.workers == 0:
        return SerialExecutor()
    try:
        return DaskExecutor(workers=args.workers, scheduler=args.scheduler)
    except (OSError, TimeoutError, ValueError) as err:
        where = f"--scheduler {args.scheduler}" if args.scheduler else "--workers"
        raise input_error(f"{where}: cannot start or reach the Dask cluster ({type(err).__name__}: "
                          f"{str(err).splitlines()[0] if str(err) else ''})") from None


def _progress(args):
    from tqdm import tqdm
    return tqdm(total=0, desc="operability", unit="case", disable=args.no_progress or not sys.stderr.isatty(),
                leave=False)


def run_operability(args, load, device_offering, input_error, interrupted):
    from .io.operability_files import write_cases_csv
    from .io.results import AtomicOutput, provenance, write_json
    from .operability import table as report
    from .operability.plots import plot_map, plot_polar
    from .operability.store import CaseStore
    from .operability.study import run_study

    cfg = load(args.file)
    device = device_offering(cfg, args.file, "operability", "operability study")
    if cfg.operability is None:
        raise input_error(f"{args.file}: operability: ocp operability needs this block (see docs/operability.md)")
    diagram = _diagram(cfg, args.file, input_error)
    out = _output_folder(args, input_error)
    _vessel_table(cfg, args.file, device, input_error)
    store = CaseStore(out / "cases.jsonl", fresh=args.fresh)
    executor = _executor(args, input_error)
    bar = _progress(args)
    try:
        run = run_study(cfg, device, executor, store, bar)
    except KeyboardInterrupt:
        raise interrupted(f"interrupted; {len(store)} finished cases kept in {store.path}: the same command "
                          f"resumes") from None
    finally:
        bar.close()
        executor.close()
    op = cfg.operability
    statistics = device.module("operability").STATISTICS
    grid_cases = len(op.controllers) * len(op.headings_deg) * len(op.tp_s) * len(op.hs_m) * len(op.seeds)
    summary = report.summary(cfg, run, diagram, executor, grid_cases)
    summary.update({"provenance": provenance(args.file), "problem": cfg.model_dump(mode="json")})
    rows = report.case_rows(cfg, run, statistics)
    print(report.format_summary(summary))
    with AtomicOutput(out) as tmp:
        write_cases_csv(tmp / "cases.csv", rows)
        write_json(tmp / "operability.json", summary)
        if not args.no_plot:
            plot_map(summary, rows, diagram, tmp / "operability.png")
            plot_polar(summary, tmp / "polar.png")
    print(f"wrote {out}/")
