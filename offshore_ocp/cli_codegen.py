"""``ocp codegen FILE --out DIR``: the C code of the file's real-time MPC step, and the
``--compiled``/``--record`` options of ``ocp simulate`` that use it."""
import shutil

CODEGEN_DEVICES_NOTE = "closed loop with an MPC"
RECORD_FILE = "controller_record.txt"


def device_controller(cfg, path, device_offering, input_error, qp_solver=None):
    """(RealTimeIteration, limiter Function) of the file's MPC."""
    codegen = device_offering(cfg, path, "codegen", CODEGEN_DEVICES_NOTE).module("codegen")
    try:
        return codegen.controller(cfg, qp_solver)
    except (ValueError, KeyError) as err:
        raise input_error(f"{path}: {err}") from None


def _manifest(args, rti):
    import casadi

    from .io.results import provenance
    L = rti.layout
    return {"format": "offshore_ocp mpc step", "provenance": provenance(args.file),
            "problem": str(args.file), "solver": "sqp-rti", "qp_solver": rti.qp_solver,
            "qp_options": rti.options, "casadi": casadi.__version__,
            "dims": {"nx": L.nx, "nu": L.nu, "nd": L.nd, "N": L.N, "nw": L.nw}}


def run_codegen(args, load, device_offering, input_error):
    from .control.codegen import build, write_sources
    from .io.output_folder import output_folder
    from .io.results import AtomicOutput
    cfg = load(args.file)
    try:
        out = output_folder(args.out, None, (), problem_file=args.file)
    except ValueError as err:
        raise input_error(str(err)) from None
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        raise input_error(f"--out {out}: exists and is not an empty folder (nothing is overwritten)")
    rti, limit = device_controller(cfg, args.file, device_offering, input_error, args.qp_solver)
    compiler = shutil.which("cc") if args.build else None
    if args.build and compiler is None:
        raise input_error("--build: no C compiler (cc) on this machine; the sources can be built elsewhere")
    try:
        with AtomicOutput(out) as tmp:
            write_sources(rti, limit, tmp, _manifest(args, rti))
            if args.build:
                build(tmp, compiler)
    except OSError as err:
        raise input_error(f"--out {out}: cannot write ({err.strerror})") from None
    except RuntimeError as err:
        raise input_error(f"--build: {err}") from None
    L = rti.layout
    print(f"sqp-rti step with {rti.qp_solver}: {L.nx} states, {L.nu} controls, {L.N} intervals, "
          f"{L.nd} motion inputs per interval")
    print(f"wrote {out}/" + ("" if args.build else f"; build with make -C {out}"))


def compiled_phases(args, cfg, device_offering, input_error):
    """The phases loaded from ``--compiled DIR``, or None."""
    if not args.compiled:
        return None
    from .control.compiled_mpc import load_compiled
    if args.controller != "mpc":
        raise input_error(f"--compiled: runs the MPC, not --controller {args.controller}")
    rti, limit = device_controller(cfg, args.file, device_offering, input_error, args.qp_solver)
    try:
        return load_compiled(args.compiled, rti, limit)
    except ValueError as err:
        raise input_error(str(err)) from None


def check_record_option(args, input_error):
    if args.record and args.controller != "mpc":
        raise input_error(f"--record: records the MPC's inputs, not --controller {args.controller}")
