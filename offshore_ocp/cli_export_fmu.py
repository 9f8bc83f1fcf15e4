"""``ocp export-fmu FILE --out DIR``: the file's controller and plant (and, for the MPC, the
replay of its predictor) as FMI 2.0 co-simulation FMUs, the OspSystemStructure.xml that
connects them and a README."""
import re
import shutil
from pathlib import Path

from .fmu.osp import system_structure
from .fmu.package import binary_platform, write_fmu
from .io.output_folder import NAME_MAX
from .version import __version__

VERB = "fmu"
OSP_FILE = "OspSystemStructure.xml"
PARTS = ("controller", "plant", "predictor")
#: the numbers the FMUs' tables may hold: they are compiled in as C initialisers (about 20
#: bytes of source each), which the C compiler takes into memory whole
MAX_TABLE_VALUES = 2_000_000
#: the periods an FMU's table may cover (one column each), checked before the tables are
#: built: an hour at 10 Hz
MAX_PERIODS = 36_000


def fmu_names(stem):
    """The C identifier the FMUs are named by: the problem file's stem in ASCII letters and
    digits, each other run of characters one underscore (CasADi's function names take no
    two in a row), starting with a letter."""
    name = re.sub(r"[^A-Za-z0-9]+", "_", stem).strip("_")
    return name if name[:1].isalpha() else f"fmu_{name}".rstrip("_")


def outputs(name):
    """Every file the verb may write into --out."""
    return (*[f"{name}_{part}.fmu" for part in PARTS], OSP_FILE, "README.md")


def _table(variables):
    rows = [f"| {v.name} | {v.unit or '-'} | {v.description} |" for v in variables]
    return "\n".join(["| name | unit | meaning |", "|---|---|---|", *rows]) if rows else "(none)"


def _variables(title, c):
    parts = [f"## {title} variables", ""]
    for kind, vs in (("Inputs", c.inputs), ("Outputs", c.outputs), ("Parameters (tunable)", c.parameters)):
        if vs:
            parts += [f"{kind}:", "", _table(vs), ""]
    return "\n".join(parts)


def readme(cfg, problem, parts, files):
    ctl, plant = parts["controller"], parts["plant"]
    end = (plant.table.shape[1] - 1) * plant.period
    listed = "\n".join(f"- `{files[k]}`: {c.description}." for k, c in parts.items())
    variables = "\n".join(_variables(k.capitalize(), c) for k, c in parts.items())
    return f"""# FMUs of {problem}

Written by `ocp export-fmu` (offshore_ocp {__version__}) from `{problem}` ({cfg.name}).
FMI 2.0 co-simulation, no Python inside; see docs/fmu.md of offshore_ocp.

{listed}
- `{OSP_FILE}`: the FMUs connected by name for DNV's Open Simulation Platform (libcosim,
  fixed step {ctl.period} s). The master's one-step transfer is part of the measurement
  delay: connected this way they give `ocp simulate`'s loop.

Every FMU steps at {ctl.period} s only (another communication step size is refused with
fmi2Error and a logged message); the plant's sea ends at {end:g} s (the file's
closed_loop.duration_s).

## Run

    # Open Simulation Platform (pip install libcosimpy)
    from libcosimpy.CosimExecution import CosimExecution
    ex = CosimExecution.from_osp_config_file(".")
    ex.step({int(round(min(60.0, end) / ctl.period))})

    # FMPy (pip install fmpy), one FMU
    from fmpy import simulate_fmu
    simulate_fmu("{files['plant']}", stop_time={min(10.0, end):g}, step_size={plant.period},
                 output_interval={plant.period})

## Rebuild for another platform

Each FMU holds its C sources in `sources/` (the FMI wrapper `fmu.c`, CasADi's generated
`fmu_functions.c`, the table `fmu_table.c`, `fmu_model.h`, the FMI 2.0 headers and their
BSD licence). Unzip, then for example on Linux

    cc -O2 -ffp-contract=off -fPIC -fvisibility=hidden -shared sources/*.c -Isources \\
       -o binaries/linux64/<modelIdentifier>.so -lm

(`.dylib` in `binaries/darwin64` on macOS, `.dll` in `binaries/win64` on Windows) and zip
again. The MPC's controller also links hpipm and BLASFEO (CasADi's wheel ships them:
`-I<casadi>/include -L<casadi> -lhpipm -lblasfeo`).

{variables}"""


def run_export_fmu(args, load, input_error):
    from .devices import device_of, offering
    from .io.output_folder import output_folder
    from .io.results import AtomicOutput
    cfg = load(args.file)
    device = device_of(cfg)
    if not device.offers(VERB):
        raise input_error(f"{args.file}: ocp export-fmu: {cfg.device} has no FMU export; the devices with one: "
                          f"{', '.join(offering(VERB))}")
    name = fmu_names(Path(args.file).stem)
    longest = max(outputs(name), key=len)
    if len(longest) > NAME_MAX:
        raise input_error(f"{args.file}: the FMUs are named by the file's name: {longest[:24]}... would be "
                          f"{len(longest)} bytes, longer than {NAME_MAX}; name the file shorter")
    try:
        out = output_folder(args.out, None, outputs(name), problem_file=args.file)
        binary_platform()
    except ValueError as err:
        raise input_error(str(err)) from None
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        raise input_error(f"--out {out}: exists and is not an empty folder (nothing is overwritten)")
    compiler = shutil.which("cc")
    if compiler is None:
        raise input_error("ocp export-fmu: no C compiler (cc) on this machine; the FMUs' binaries are built with it")
    loop = cfg.closed_loop
    periods = round(loop.duration_s / loop.period_s)
    if periods > MAX_PERIODS:
        raise input_error(f"{args.file}: closed_loop.duration_s: {loop.duration_s:g} s of {loop.period_s:g} s periods "
                          f"are {periods:,} periods, more than an FMU's table covers ({MAX_PERIODS:,}); "
                          "export a shorter loop")
    try:
        parts = device.module(VERB).components(cfg, name, args.controller)
        structure = system_structure(parts, {k: f"{name}_{k}.fmu" for k in parts})
    except (ValueError, KeyError) as err:
        raise input_error(f"{args.file}: {err}") from None
    values = sum(0 if c.table is None else c.table.size for c in parts.values())
    if values > MAX_TABLE_VALUES:
        raise input_error(f"{args.file}: closed_loop.duration_s: {loop.duration_s:g} s of {loop.period_s:g} s periods "
                          f"give the FMUs tables of {values:,} numbers, more than {MAX_TABLE_VALUES:,} (C source "
                          "a compiler takes in a minute); export a shorter loop")
    files = {k: f"{name}_{k}.fmu" for k in parts}
    try:
        with AtomicOutput(out) as tmp:
            for k, c in parts.items():
                write_fmu(c, tmp / files[k], __version__, compiler)
            (tmp / OSP_FILE).write_text(structure)
            (tmp / "README.md").write_text(readme(cfg, Path(args.file).name, parts, files))
    except OSError as err:
        raise input_error(f"--out {out}: cannot write ({err.strerror})") from None
    except RuntimeError as err:
        raise input_error(f"ocp export-fmu: {err}") from None
    ctl, plant = parts["controller"], parts["plant"]
    print(f"controller: {len(ctl.inputs)} inputs, {len(ctl.outputs)} outputs, {len(ctl.parameters)} parameters, "
          f"period {ctl.period} s; plant: {len(plant.outputs)} outputs over "
          f"{(plant.table.shape[1] - 1) * plant.period:g} s" + ("; the predictor replayed" if "predictor" in parts
                                                               else ""))
    print(f"wrote {out}/")
