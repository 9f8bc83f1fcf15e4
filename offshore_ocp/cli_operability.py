"""``ocp operability FILE``: the study of the file's ``operability`` block, its files and plots."""
import os
import sys
from pathlib import Path

OUTPUTS = ("cases.csv", "operability.json", "operability.png", "polar.png", "cases.jsonl")


#: --workers at most this many per core: a case runs on one core, more workers only share them
WORKERS_PER_CORE = 4
#: memory of one idle worker process with the toolkit and CasADi loaded, with room for a case
#: (measured: 0.2 GB resident after a jib-crane case, loaded machine)
WORKER_BYTES = 0.3e9


def check_execution(args, input_error):
    """The options of where the cases run, checked before anything starts or is created."""
    if args.scheduler is not None and not args.scheduler.strip():
        raise input_error("--scheduler: an empty address; give one (tcp://host:8786), or leave the option out "
                          "for a local cluster")
    if args.scheduler:
        check_scheduler_address(args.scheduler, input_error)
    if args.scheduler and args.workers is not None:
        raise input_error("--workers and --scheduler: give one (the cluster has its own workers)")
    if args.scheduler and args.dashboard:
        raise input_error("--dashboard and --scheduler: the dashboard is the local cluster's; an existing "
                          "cluster's scheduler serves its own")
    if args.workers == 0 and args.dashboard:
        raise input_error("--dashboard and --workers 0: the dashboard is the local cluster's; --workers 0 runs "
                          "in this process")
    if args.workers is None or args.scheduler:
        return
    if args.workers < 0:
        raise input_error(f"--workers {args.workers}: must be >= 0 (0: in this process)")
    cores = os.cpu_count() or 1
    most = WORKERS_PER_CORE * cores
    digits = str(args.workers)
    shown = digits if len(digits) <= 12 else f"{digits[:6]}... ({len(digits)} digits)"
    if args.workers > most:
        raise input_error(f"--workers {shown}: at most {most} ({WORKERS_PER_CORE} per core, {cores} cores here): a "
                          "case runs on one core, more workers only share the cores and each takes memory")
    _check_worker_resources(args.workers, shown, input_error)


#: the transports of Dask that reach another process (inproc stays in this one)
SCHEDULER_SCHEMES = ("tcp", "tls", "ws", "wss", "ucx")


def check_scheduler_address(address, input_error):
    """A scheduler's address is [scheme://]host[:port]; refused in one line before any connection."""
    from distributed.comm.addressing import parse_address, parse_host_port
    shown = address if len(address) <= 80 else f"{address[:60]}... ({len(address)} characters)"

    def refuse(reason):
        return input_error(f"--scheduler {shown}: {reason}; give tcp://host:8786 (or tls:// for a cluster "
                           "with TLS)")
    try:
        scheme, location = parse_address(address.strip())
        host, port = parse_host_port(location, 8786)
    except (ValueError, TypeError) as err:
        raise refuse(f"not a scheduler address ({str(err).splitlines()[0][:120]})") from None
    if scheme not in SCHEDULER_SCHEMES:
        raise refuse(f"the scheme {scheme!r} is none of {', '.join(SCHEDULER_SCHEMES)}")
    if not host or len(host) > 253:
        raise refuse("no host" if not host else f"a host name of {len(host)} characters (at most 253)")
    if not 0 < int(port) < 65536:
        raise refuse(f"the port {port} is not 1 to 65535")


def _check_worker_resources(workers, shown, input_error):
    """Workers the process's memory or process limit cannot hold are refused before one starts."""
    import resource

    from .ocp.size import SHARE, machine_memory_bytes, memory_phrase
    have = machine_memory_bytes()
    if have is not None and workers * WORKER_BYTES > SHARE * have:
        raise input_error(f"--workers {shown}: {workers} worker processes need about "
                          f"{workers * WORKER_BYTES / 1e9:.1f} GB, {memory_phrase(have)}")
    try:
        processes = resource.getrlimit(resource.RLIMIT_NPROC)[0]
    except (AttributeError, ValueError, OSError):
        return
    if processes != resource.RLIM_INFINITY and workers + 2 > processes:
        raise input_error(f"--workers {shown}: the process limit (ulimit -u) is {processes}; the workers, their "
                          "scheduler and this process need more")


def _output_folder(args, input_error):
    """The study's folder, checked (it is made with the first finished case: the store)."""
    from .io.output_folder import output_folder
    try:
        return output_folder(args.out, Path("results") / (Path(args.file).stem + "_operability"), OUTPUTS,
                             problem_file=args.file)
    except ValueError as err:
        raise input_error(str(err)) from None


def _store(out, args, input_error):
    from .operability.store import CaseStore, StoreError
    try:
        return CaseStore(out / "cases.jsonl", fresh=args.fresh)
    except StoreError as err:
        raise input_error(str(err)) from None


def scatter_diagram(cfg, path, input_error):
    """The diagram of ``operability.scatter.file`` (or the shipped one), read as the study does."""
    from .io.operability_files import scatter_path
    from .operability.scatter import read_scatter
    file = scatter_path(cfg, path)
    if file is not None and file.resolve() == Path(path).resolve():
        raise input_error(f"{path}: operability.scatter.file: {file} is the problem file itself, not a scatter table")
    try:
        return read_scatter(file)
    except (ValueError, OSError) as err:
        raise input_error(f"{path}: operability.scatter.file: {err}") from None


def vessel_table(cfg, path, device, input_error):
    """Read (or, for a hull, compute and cache) the RAO table once here, before the workers
    start: a bad file is refused at once, and a hull is not computed by every worker. Each
    Tp of the grid is checked against the table's periods (the largest Hs's sea)."""
    if not device.offers("vessel"):
        return
    from .analysis.vessel_response import SeaPart, check_sea_band
    op = cfg.operability
    try:
        view = device.module("vessel").view(cfg)
        gamma = getattr(getattr(getattr(cfg, "vessel", None), "sea_state", None), "gamma", None)
        check_sea_band(view.rao, [SeaPart(max(op.hs_m), tp, 180.0, gamma, None) for tp in op.tp_s])
    except ValueError as err:
        raise input_error(f"{path}: {err}") from None


def _executor(args, input_error):
    from .operability.executors import DaskExecutor, SerialExecutor
    if args.workers == 0:
        return SerialExecutor()
    try:
        return DaskExecutor(workers=args.workers, scheduler=args.scheduler, dashboard=args.dashboard)
    except (OSError, TimeoutError, ValueError) as err:
        where = f"--scheduler {args.scheduler}" if args.scheduler else "--workers"
        raise input_error(f"{where}: cannot start or reach the Dask cluster ({type(err).__name__}: "
                          f"{str(err).splitlines()[0] if str(err) else ''})") from None


def _stopped_line(store):
    """What a signal leaves: the store named only when it holds cases."""
    from .io import signals
    what = signals.describe(signals.received())
    if len(store) and store.path.exists():
        return f"{what}; {len(store)} finished cases kept in {store.path}: the same command resumes"
    return f"{what}; no case finished, nothing written"


def _progress(args):
    from tqdm import tqdm
    return tqdm(total=0, desc="operability", unit="case", disable=args.no_progress or not sys.stderr.isatty(),
                leave=False)


def run_operability(args, load, device_offering, input_error, interrupted):
    from .io.operability_files import write_cases_csv
    from .io.results import AtomicOutput, provenance, write_json
    from .operability import table as report
    from .operability.plots import plot_map, plot_polar
    from .operability.study import run_study

    check_execution(args, input_error)
    cfg = load(args.file)
    device = device_offering(cfg, args.file, "operability", "operability study")
    if cfg.operability is None:
        raise input_error(f"{args.file}: operability: ocp operability needs this block (see docs/operability.md)")
    diagram = scatter_diagram(cfg, args.file, input_error)
    out = _output_folder(args, input_error)
    vessel_table(cfg, args.file, device, input_error)
    store = _store(out, args, input_error)
    executor = _executor(args, input_error)
    if args.dashboard:
        print(f"dashboard: {executor.dashboard_link}", flush=True)
    bar = _progress(args)
    try:
        run = run_study(cfg, device, executor, store, bar)
    except KeyboardInterrupt:
        raise interrupted(_stopped_line(store)) from None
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
