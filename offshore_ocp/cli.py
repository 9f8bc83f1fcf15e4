"""The ``ocp`` command.

    ocp [--version] [--traceback] VERB ...
    ocp validate FILE
    ocp solve FILE [--method ipopt|sqp|nelder-mead|ik|pid] [--out DIR] [--no-plot]
    ocp verify FILE [--from DIR] [--method ...] [--out DIR] [--no-plot]
    ocp sweep FILE [--out DIR] [--no-plot]        (reel lay: the Fig. 10.38 surfaces)
    ocp simulate FILE [--controller mpc|pid|open-loop|idle] [--solver sqp|sqp-rti|fatrop|ipopt]
                 [--qp-solver hpipm|qrqp|osqp|daqp] [--predictor multistep|kalman|autoregressive|perfect]
                 [--compiled DIR] [--record] [--out DIR] [--no-plot]   (A-frame, jib crane)
    ocp codegen FILE --out DIR [--qp-solver ...] [--build]   (the MPC step as C code)
    ocp export-fmu FILE --out DIR [--controller pid|mpc]   (controller and plant as FMI 2.0 FMUs)
    ocp operability FILE [--out DIR] [--workers N] [--scheduler ADDRESS] [--dashboard] [--fresh]
                 [--no-plot] [--no-progress]        (the file's operability block, on Dask)
    ocp vessel FILE [--hs M --tp S [--heading-deg D]] [--out DIR] [--no-plot]
                 (the RAO table, and in a sea the motions of the vessel and the device's points)
    ocp windows FILE [--study DIR] [--run-study [--workers N]] [--out DIR] [--no-plot]
                 (weather windows, waiting times and campaigns on a hindcast)

Exit codes: 0 done, 1 the solver failed (nothing written), 2 bad input (one line on stderr
naming the key and the reason), 130 interrupted, 143 terminated (SIGTERM).
"""
import argparse
import sys
from pathlib import Path

from .io import signals

#: the files each writing verb puts into --out, checked before the work starts
OUTPUTS = {"solve": ("summary.json", "trajectories.csv", "result.png"),
           "verify": ("verify.json", "verify.png"), "sweep": ("sweep.json", "sweep.png"),
           "simulate": ("summary.json", "trajectories.csv", "solve_times.csv", "simulate.png",
                        "controller_record.txt"),
           "vessel": ("vessel.json", "vessel.png"),
           "windows": ("windows.json", "windows.csv", "windows.png", "campaign.png", "report.html")}


class InputError(Exception):
    """Bad input: exit code 2."""


class SolveFailed(Exception):
    """The solver did not succeed: exit code 1."""


class Interrupted(Exception):
    """Stopped by the user (Ctrl-C): exit code 130, with what was kept."""


def output_folder(args, verb, default):
    """``--out`` (else ``default``) checked for ``verb``'s files before any work."""
    from .io.output_folder import output_folder as checked
    try:
        return checked(args.out, default, OUTPUTS[verb], problem_file=args.file)
    except ValueError as err:
        raise InputError(str(err)) from None


def _load(path):
    from .io.config import ConfigError, load_config
    try:
        return load_config(path)
    except ConfigError as err:
        raise InputError(str(err)) from None


def _build(cfg, path, method):
    from .devices import build_problem
    try:
        return build_problem(cfg, source=path, method=method)
    except (ValueError, KeyError) as err:
        raise InputError(f"{path}: {err}") from None


def cmd_validate(args):
    cfg = _load(args.file)
    ocp = _build(cfg, args.file, cfg.solver.method)
    check_named_files(cfg, args.file)
    print(f"{args.file}: ok ({cfg.device}, {ocp.horizon:g} s, {ocp.intervals} intervals, "
          f"{ocp.n_decisions} drive decisions, method {cfg.solver.method})")


def check_named_files(cfg, path):
    """Every file the problem names, read as the verb that uses it reads it: the operability
    study's scatter table and the RAO table a sea names (a hull mesh is checked when it is
    computed: that is the solve itself)."""
    from .devices import device_of
    device = device_of(cfg)
    if getattr(cfg, "operability", None) is not None and device.offers("operability"):
        from .cli_operability import scatter_diagram
        scatter_diagram(cfg, path, InputError)
    if device.offers("vessel") and "'rao_file': '" in repr(cfg.model_dump()):
        try:
            device.module("vessel").view(cfg)
        except ValueError as err:
            raise InputError(f"{path}: {err}") from None


def solver_options(cfg, method, progress):
    """Keyword options of ``ocp.solve`` / a device's ``solve`` for this file and method."""
    if method == "nelder-mead":
        nm = cfg.solver.nelder_mead
        return {"max_evaluations": nm.max_evaluations, "penalty": nm.penalty, "progress": progress}
    if method == "ik":
        return {}
    options = {"threads": cfg.solver.threads, "jit": cfg.solver.jit}
    if method == "ipopt":
        options["options"] = {"ipopt.tol": cfg.solver.ipopt.tol,
                              "ipopt.max_iter": cfg.solver.ipopt.max_iter,
                              "ipopt.linear_solver": cfg.solver.ipopt.linear_solver}
        options["hessian"] = cfg.solver.ipopt.hessian
        options["path_curvature"] = cfg.solver.ipopt.path_curvature
    return options


def solve_file(path, method=None, progress=True):
    """Load, solve and simulate the idle reference: (cfg, ocp, result, idle)."""
    from .devices import device_of
    cfg = _load(path)
    method = method or cfg.solver.method
    device = device_of(cfg)
    if method not in device.methods:
        raise InputError(f"{path}: --method {method}: {cfg.device} takes one of {', '.join(device.methods)}")
    ocp = _build(cfg, path, method)
    bar = None
    if method == "nelder-mead" and progress:
        from tqdm import tqdm
        bar = tqdm(total=cfg.solver.nelder_mead.max_evaluations, desc="Nelder-Mead", unit="eval",
                   disable=not sys.stderr.isatty(), leave=False)
    options = solver_options(cfg, method, bar)
    try:
        result = device.problem.solve(cfg, ocp, method, options)
    except RuntimeError as err:
        raise SolveFailed(f"{path}: solver {method} failed: {str(err).splitlines()[-1]}") from None
    finally:
        if bar is not None:
            bar.close()
    signals.check()                     # a Ctrl-C the solver turned into a status stops here
    idle = ocp.simulate()
    return cfg, ocp, result, idle


def cmd_report(args, cfg, device, out):
    """``ocp solve`` for devices whose main job is a set of runs, not one OCP (reel lay)."""
    from .io.results import provenance

    method = args.method or cfg.solver.method
    if method not in device.methods:
        raise InputError(f"{args.file}: --method {method}: {cfg.device} takes one of "
                         f"{', '.join(device.methods)}")
    problem = device.problem
    ocp = _build(cfg, args.file, method)        # the same checks as ocp validate
    try:
        summary, table, plotter, success = problem.report(cfg, ocp, method)
    except RuntimeError as err:
        raise SolveFailed(f"{args.file}: solver {method} failed: {str(err).splitlines()[-1]}") from None
    signals.check()
    summary.update({"method": method, "provenance": provenance(args.file),
                    "problem": cfg.model_dump(mode="json")})
    print(problem.format_summary(summary))
    if not success:
        raise SolveFailed(f"{args.file}: solver {method} failed with status "
                          f"{summary['optimal']['status']}; nothing written")
    write_outputs(args, out, {"summary.json": summary}, {"trajectories.csv": table}, ("result.png", plotter))


def check_finite(path, files):
    """A NaN or infinity in a result ({file name: data}) fails the run: exit 1, nothing written."""
    from .io.finite import first_non_finite
    for name, data in files.items():
        where = first_non_finite(data)
        if where:
            raise SolveFailed(f"{path}: the result is not finite ({name}: {where}); nothing written")


def write_outputs(args, out, json_files, csv_files, plot, writers=None):
    """Write the files into the folder ``out`` (checked by :func:`output_folder`) atomically;
    ``writers``: {file name: write(path)} for other files."""
    from .io.results import AtomicOutput, write_csv, write_json

    check_finite(args.file, {**json_files, **csv_files})
    with AtomicOutput(out) as tmp:
        for name, data in json_files.items():
            write_json(tmp / name, data)
        for name, data in csv_files.items():
            write_csv(tmp / name, data)
        for name, write in (writers or {}).items():
            write(tmp / name)
        if not args.no_plot:
            plot[1](tmp / plot[0])
    print(f"wrote {out}/")


def _device_offering(cfg, path, verb, what):
    """The file's device, which must offer ``verb``."""
    from .devices import device_of, offering
    device = device_of(cfg)
    if not device.offers(verb):
        raise InputError(f"{path}: ocp {verb}: {cfg.device} has no {what}; the devices with one: "
                         f"{', '.join(offering(verb))}")
    return device


def cmd_sweep(args):
    from .io.results import provenance

    cfg = _load(args.file)
    sweeper = _device_offering(cfg, args.file, "sweep", "sweep").module("sweep")
    out = output_folder(args, "sweep", Path("results") / (Path(args.file).stem + "_sweep"))
    ocp = _build(cfg, args.file, cfg.solver.method)
    table, plotter = sweeper.sweep(cfg, ocp.setup.lay)
    table["provenance"] = provenance(args.file)
    table["problem"] = cfg.model_dump(mode="json")
    print(sweeper.format_sweep(table))
    write_outputs(args, out, {"sweep.json": table}, {}, ("sweep.png", plotter))


def cmd_simulate(args):
    from .cli_codegen import RECORD_FILE, check_record_option, compiled_phases
    from .io.results import provenance

    cfg = _load(args.file)
    device = _device_offering(cfg, args.file, "simulate", "closed loop in a sea").module("simulate")
    out = output_folder(args, "simulate", Path("results") / f"{Path(args.file).stem}_{args.controller}")
    check_record_option(args, InputError)
    compiled = compiled_phases(args, cfg, _device_offering, InputError)
    try:
        result, summary = device.simulate(cfg, args.controller, args.solver, args.predictor,
                                          progress=not args.no_progress, qp_solver=args.qp_solver,
                                          compiled=compiled, keep_record=bool(args.record))
    except (ValueError, KeyError) as err:
        raise InputError(f"{args.file}: {err}") from None
    except (RuntimeError, FloatingPointError) as err:
        raise SolveFailed(f"{args.file}: closed loop failed: {str(err).splitlines()[-1]}; nothing written") from None
    signals.check()
    summary.update({"provenance": provenance(args.file), "problem": cfg.model_dump(mode="json")})
    print(device.format_summary(summary))
    csv = {"trajectories.csv": device.trajectory_table(result)}
    if result.steps is not None:
        csv["solve_times.csv"] = result.steps
    record = {RECORD_FILE: result.controller_record.write} if args.record else {}
    write_outputs(args, out, {"summary.json": summary}, csv,
                  ("simulate.png", lambda path: device.plot(result, summary, path)), record)


def cmd_codegen(args):
    from .cli_codegen import run_codegen
    run_codegen(args, _load, _device_offering, InputError)


def cmd_export_fmu(args):
    from .cli_export_fmu import run_export_fmu
    run_export_fmu(args, _load, InputError)


def cmd_operability(args):
    from .cli_operability import run_operability
    run_operability(args, _load, _device_offering, InputError, Interrupted)


def cmd_vessel(args):
    from .cli_vessel import run_vessel
    run_vessel(args, _load, _device_offering, InputError, output_folder, write_outputs)


def cmd_windows(args):
    from .cli_operability import run_operability
    from .cli_windows import run_windows_verb

    def run_study(folder):
        # ocp operability's own options and defaults, so that the study runs as that verb would
        study_args = parser().parse_args(["operability", args.file, "--out", str(folder)])
        study_args.workers, study_args.no_progress = args.workers, args.no_progress
        run_operability(study_args, _load, _device_offering, InputError, Interrupted)
    run_windows_verb(args, _load, InputError, output_folder, check_finite, run_study)


def cmd_solve(args):
    from .devices import device_of
    from .io.results import AtomicOutput, provenance, write_csv, write_json

    cfg = _load(args.file)
    out = output_folder(args, "solve", Path("results") / Path(args.file).stem)
    if device_of(cfg).solve_kind == "runs":
        return cmd_report(args, cfg, device_of(cfg), out)
    cfg, ocp, result, idle = solve_file(args.file, args.method)
    device = device_of(cfg).problem
    st = result.stats
    summary = {
        **device.summary(ocp, result, idle),
        "method": st.get("method"), "solver": st.get("solver"), "status": st.get("status"),
        "success": result.success, "iterations": st.get("iterations"),
        "evaluations": st.get("evaluations"), "build_time_s": st.get("build_time_s"),
        "solve_time_s": st.get("solve_time_s"), "max_bound_violation": st.get("max_violation"),
        "drive": {name: par.describe() for name, par in ocp.drive_functions.items()},
        "decisions": len(result.theta), "intervals": ocp.intervals, "horizon_s": ocp.horizon,
        "steps_per_interval": ocp.steps, "solver_stats": st, "provenance": provenance(args.file),
        "problem": cfg.model_dump(mode="json"),
    }
    print(device.format_summary(summary))
    print(format_solver_line(summary))
    if not result.success:
        raise SolveFailed(f"{args.file}: solver {summary['method']} failed with status "
                          f"{summary['status']}; nothing written")
    table = device.trajectory_table(ocp, result, idle)
    check_finite(args.file, {"summary.json": summary, "trajectories.csv": table})
    with AtomicOutput(out) as tmp:
        write_json(tmp / "summary.json", summary)
        write_csv(tmp / "trajectories.csv", table)
        if not args.no_plot:
            device.plot(ocp, result, idle, tmp / "result.png")
    print(f"wrote {out}/")


def cmd_verify(args):
    from .io.results import AtomicOutput, provenance, write_json

    cfg = _load(args.file)
    device = _device_offering(cfg, args.file, "verify", "full model")
    verifier = device.module("verify")
    if cfg.full_model is None:
        raise InputError(f"{args.file}: full_model: required by ocp verify (the full model's data)")
    if hasattr(verifier, "check_size"):
        try:
            verifier.check_size(cfg)
        except ValueError as err:
            raise InputError(f"{args.file}: {err}") from None
    out = output_folder(args, "verify", Path(args.source) if args.source
                        else Path("results") / Path(args.file).stem)
    if args.source:
        from .io.trajectory_file import read_trajectories
        path = Path(args.source) / "trajectories.csv"
        if not path.is_file():
            raise InputError(f"{args.source}: --from: no trajectories.csv there (run ocp solve first)")
        try:
            traj = read_trajectories(path, verifier.COLUMNS, cfg.horizon_s)
        except (ValueError, OSError) as err:
            raise InputError(str(err) if isinstance(err, ValueError) else f"{path}: {err.strerror}") from None
        if hasattr(verifier, "check_drive"):
            try:
                verifier.check_drive(cfg, traj, path)
            except ValueError as err:
                raise InputError(str(err)) from None
        horizon, source = float(traj["t_s"][-1]), str(path)
    else:
        _, ocp, result, idle = solve_file(args.file, args.method)
        if not result.success:
            raise SolveFailed(f"{args.file}: solver failed with status {result.stats.get('status')}; "
                              "nothing written")
        traj = device.problem.trajectory_table(ocp, result, idle)
        horizon, source = ocp.horizon, "solved now"
    report, plot_data = verifier.verify(cfg, traj, horizon)
    signals.check()
    report["drive_from"] = source
    report["provenance"] = provenance(args.file)
    print(verifier.format_report(report))
    check_finite(args.file, {"verify.json": report})
    with AtomicOutput(out) as tmp:
        write_json(tmp / "verify.json", report)
        if not args.no_plot:
            verifier.plot(cfg, traj, plot_data, tmp / "verify.png")
    print(f"wrote {out}/verify.json")


def format_solver_line(s):
    work = (f"{s['evaluations']} evaluations" if s.get("evaluations") is not None
            else f"{s['iterations']} iterations")
    return (f"solver: {s['method']} status {s['status']}, {work}, "
            f"build {s['build_time_s']:.2f} s, solve {s['solve_time_s']:.2f} s")


class OneLineParser(argparse.ArgumentParser):
    """argparse whose usage errors are one line and exit code 2."""

    def error(self, message):
        self.exit(2, f"error: {self.prog}: {message} (see --help)\n")


def parser():
    from .control.prediction import PREDICTORS
    from .control.qp_solvers import QP_SOLVERS
    from .ocp import METHODS
    from .version import __version__
    ap = OneLineParser(prog="ocp", description="Optimal control of offshore cranes.")
    ap.add_argument("--version", action="version", version=f"ocp (offshore_ocp) {__version__}")
    ap.add_argument("--traceback", action="store_true",
                    help="on an internal error, print the stack (for developers) instead of one line")
    sub = ap.add_subparsers(dest="command", required=True, parser_class=OneLineParser)
    v = sub.add_parser("validate", help="check a problem file without solving")
    v.add_argument("file")
    v.set_defaults(func=cmd_validate)
    s = sub.add_parser("solve", help="solve a problem file and write summary, trajectories, plot")
    s.add_argument("file")
    s.add_argument("--method", choices=METHODS + ("ik", "pid"), default=None,
                   help="default: the file's solver.method")
    s.add_argument("--out", default=None, help="output folder (default results/<file stem>)")
    s.add_argument("--no-plot", action="store_true", help="skip result.png")
    s.set_defaults(func=cmd_solve)
    v = sub.add_parser("verify", help="replay the optimised drive on the full (RFEM) model")
    v.add_argument("file")
    v.add_argument("--from", dest="source", default=None,
                   help="a folder written by ocp solve (default: solve now)")
    v.add_argument("--method", choices=METHODS, default=None, help="when solving now")
    v.add_argument("--out", default=None, help="output folder (default: --from DIR or results/<stem>)")
    v.add_argument("--no-plot", action="store_true", help="skip verify.png")
    v.set_defaults(func=cmd_verify)
    w = sub.add_parser("sweep", help="passive vs active over a grid of seas (reel lay, Fig. 10.38)")
    w.add_argument("file")
    w.add_argument("--out", default=None, help="output folder (default results/<file stem>_sweep)")
    w.add_argument("--no-plot", action="store_true", help="skip sweep.png")
    w.set_defaults(func=cmd_sweep)
    m = sub.add_parser("simulate", help="a controller in closed loop in the file's sea (A-frame, jib crane)")
    m.add_argument("file")
    m.add_argument("--controller", choices=("mpc", "pid", "open-loop", "idle"), default="mpc")
    m.add_argument("--solver", choices=("sqp", "sqp-rti", "fatrop", "ipopt"), default=None,
                   help="the MPC's solver (default: closed_loop.mpc.solver)")
    m.add_argument("--qp-solver", choices=QP_SOLVERS, default=None,
                   help="the QP solver of sqp and sqp-rti (default: closed_loop.mpc.qp_solver)")
    m.add_argument("--compiled", default=None, metavar="DIR",
                   help="run the MPC step generated by ocp codegen into DIR (sqp-rti)")
    m.add_argument("--record", action="store_true",
                   help="also write controller_record.txt: the MPC's inputs and commands per sample "
                        "(what the generated replay program reads)")
    m.add_argument("--predictor", choices=PREDICTORS, default=None,
                   help="default: closed_loop.mpc.predictor")
    m.add_argument("--out", default=None, help="output folder (default results/<file stem>_<controller>)")
    m.add_argument("--no-plot", action="store_true", help="skip simulate.png")
    m.add_argument("--no-progress", action="store_true", help="no progress bar")
    m.set_defaults(func=cmd_simulate)
    g = sub.add_parser("codegen", help="the file's real-time MPC step (sqp-rti) as C code, with a build "
                                       "file and a replay program")
    g.add_argument("file")
    g.add_argument("--out", required=True, help="an empty or new folder for the sources")
    g.add_argument("--qp-solver", choices=QP_SOLVERS, default=None,
                   help="default: closed_loop.mpc.qp_solver, else hpipm")
    g.add_argument("--build", action="store_true", help="compile with the machine's cc as the Makefile does")
    g.set_defaults(func=cmd_codegen)
    f = sub.add_parser("export-fmu", help="the file's controller and plant as FMI 2.0 co-simulation FMUs, "
                                          "with OspSystemStructure.xml")
    f.add_argument("file")
    f.add_argument("--out", required=True, help="an empty or new folder for the FMUs")
    f.add_argument("--controller", choices=("pid", "mpc"), default="pid",
                   help="the controller FMU's law: the feedforward + PID, or the MPC as sqp-rti with its motion "
                        "prediction as inputs")
    f.set_defaults(func=cmd_export_fmu)
    o = sub.add_parser("operability", help="limiting Hs per Tp and heading, and workability, over the file's "
                                           "operability grid (on Dask)")
    o.add_argument("file")
    o.add_argument("--out", default=None, help="output folder, also the store of finished cases "
                                               "(default results/<file stem>_operability)")
    o.add_argument("--workers", type=int, default=None,
                   help="worker processes of the local Dask cluster (default: one per core; 0: run in this "
                        "process, no Dask)")
    o.add_argument("--scheduler", default=None, help="run on an existing Dask cluster, e.g. tcp://host:8786")
    o.add_argument("--dashboard", action="store_true",
                   help="serve the local cluster's Dask dashboard on a free port of 127.0.0.1 (default: none)")
    o.add_argument("--fresh", action="store_true", help="forget the stored cases and run everything")
    o.add_argument("--no-plot", action="store_true", help="skip operability.png and polar.png")
    o.add_argument("--no-progress", action="store_true", help="no progress bar")
    o.set_defaults(func=cmd_operability)
    e = sub.add_parser("vessel", help="the RAO table, and in a sea the significant motions of the vessel and "
                                      "the device's points")
    e.add_argument("file")
    e.add_argument("--hs", type=float, default=None, help="a sea of this Hs, m (default: the file's sea state)")
    e.add_argument("--tp", type=float, default=None, help="and this Tp, s")
    e.add_argument("--heading-deg", type=float, default=None, help="and this heading, deg (default 180)")
    e.add_argument("--out", default=None, help="output folder (default results/<file stem>_vessel)")
    e.add_argument("--no-plot", action="store_true", help="skip vessel.png")
    e.set_defaults(func=cmd_vessel)
    n = sub.add_parser("windows", help="weather windows, waiting times per month and campaigns on a hindcast, from "
                                       "a finished operability study or a fixed Hs limit")
    n.add_argument("file")
    n.add_argument("--study", default=None, metavar="DIR",
                   help="the finished operability study (default results/<file stem>_operability)")
    n.add_argument("--run-study", action="store_true",
                   help="run the study into that folder first when it holds no finished one")
    n.add_argument("--workers", type=int, default=None, help="with --run-study: as ocp operability --workers")
    n.add_argument("--out", default=None, help="output folder (default results/<file stem>_windows)")
    n.add_argument("--no-plot", action="store_true", help="skip windows.png, campaign.png and report.html")
    n.add_argument("--no-progress", action="store_true", help="no progress bar (with --run-study)")
    n.set_defaults(func=cmd_windows)
    return ap


def main(argv=None):
    previous = signals.install()
    try:
        args = parser().parse_args(argv)
        return _run(args)
    except KeyboardInterrupt:
        return _stopped()
    finally:
        signals.restore(previous)


def _run(args):
    """The verb's exit code; a signal turns whatever it caused into 'interrupted'."""
    from .io.quiet import plain_text_plots, quiet_libraries
    try:
        with quiet_libraries(not args.traceback):
            if not getattr(args, "no_plot", True):
                plain_text_plots()
            args.func(args)
    except InputError as err:
        return _stopped() if signals.received() else _fail(err, 2)
    except SolveFailed as err:
        return _stopped() if signals.received() else _fail(err, 1)
    except Interrupted as err:
        return _fail(err, signals.EXIT_CODES.get(signals.received(), 130))
    except KeyboardInterrupt:
        return _stopped()
    except Exception as err:  # a bug, not bad input: one line unless the developer asks for the stack
        if signals.received():
            return _stopped()
        if args.traceback:
            raise
        return _fail(f"internal error ({type(err).__name__}: {err}); nothing written", 1)
    return _stopped() if signals.received() else 0


def _fail(message, code):
    print(f"error: {message}", file=sys.stderr)
    return code


def _stopped():
    signum = signals.received()
    return _fail(f"{signals.describe(signum)}; nothing written", signals.EXIT_CODES.get(signum, 130))

if __name__ == "__main__":
    sys.exit(main())
