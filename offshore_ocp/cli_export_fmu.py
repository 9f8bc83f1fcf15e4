"""``ocp export-fmu FILE --out DIR``: the file's controller and plant as FMI 2.0
co-simulation FMUs, the OspSystemStructure.xml that connects them and a README."""
import re
import shutil
from pathlib import Path

from .fmu.osp import system_structure, unconnected
from .fmu.package import binary_platform, write_fmu
from .version import __version__

VERB = "fmu"


def fmu_names(stem):
    """The C identifier the FMUs are named by (the problem file's stem)."""
    name = re.sub(r"\W", "_", stem)
    return name if name[:1].isalpha() else f"fmu_{name}"


def outputs(name):
    return (f"{name}_controller.fmu", f"{name}_plant.fmu", "OspSystemStructure.xml", "README.md")


def _table(variables):
    rows = [f"| {v.name} | {v.unit or '-'} | {v.description} |" for v in variables]
    return "\n".join(["| name | unit | meaning |", "|---|---|---|", *rows]) if rows else "(none)"


def _osp_lines(ctl, plant):
    missing = unconnected(ctl, plant)
    if not missing:
        return f"""- `OspSystemStructure.xml`: the two connected by name for DNV's Open Simulation Platform
  (libcosim, fixed step {ctl.period} s). The master's one-step transfer is part of the
  measurement delay: connected this way they give `ocp simulate`'s loop."""
    return f"""- no `OspSystemStructure.xml`: {len(missing)} of the controller's inputs (the motion prediction,
  `{missing[0]}` ...) have no source among the plant's outputs; a predictor of the
  simulator's own supplies them (docs/fmu.md of offshore_ocp)."""


def readme(cfg, problem, ctl, plant, files):
    c_fmu, p_fmu = files[0], files[1]
    plant_end = (plant.table.shape[1] - 1) * plant.period
    run = f"""    # Open Simulation Platform (pip install libcosimpy)
    from libcosimpy.CosimExecution import CosimExecution
    ex = CosimExecution.from_osp_config_file(".")
    ex.step({int(round(60 / ctl.period))})

""" if not unconnected(ctl, plant) else ""
    return f"""# FMUs of {problem}

Written by `ocp export-fmu` (offshore_ocp {__version__}) from `{problem}` ({cfg.name}).
FMI 2.0 co-simulation, no Python inside; see docs/fmu.md of offshore_ocp.

- `{c_fmu}`: {ctl.description}. Steps at {ctl.period} s only (another communication
  step size is refused with fmi2Error and a logged message).
- `{p_fmu}`: {plant.description}, for {plant_end:g} s (the file's closed_loop.duration_s).
{_osp_lines(ctl, plant)}

## Run

{run}    # FMPy (pip install fmpy)
    from fmpy import simulate_fmu
    simulate_fmu("{p_fmu}", stop_time=10.0, step_size={plant.period}, output_interval={plant.period})

## Rebuild for another platform

Each FMU holds its C sources in `sources/` (the FMI wrapper `fmu.c`, CasADi's generated
`fmu_functions.c`, the table `fmu_table.c`, `fmu_model.h`, the FMI 2.0 headers and their
BSD licence). Unzip, then for example on Linux

    cc -O2 -ffp-contract=off -fPIC -fvisibility=hidden -shared sources/*.c -Isources \\
       -o binaries/linux64/<modelIdentifier>.so -lm

(`.dylib` in `binaries/darwin64` on macOS, `.dll` in `binaries/win64` on Windows) and zip again.

## Controller variables

Inputs:

{_table(ctl.inputs)}

Outputs:

{_table(ctl.outputs)}

Parameters (tunable):

{_table(ctl.parameters)}

## Plant variables

Inputs:

{_table(plant.inputs)}

Outputs:

{_table(plant.outputs)}
"""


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
    files = outputs(name)
    try:
        out = output_folder(args.out, None, files, problem_file=args.file)
        binary_platform()
    except ValueError as err:
        raise input_error(str(err)) from None
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        raise input_error(f"--out {out}: exists and is not an empty folder (nothing is overwritten)")
    compiler = shutil.which("cc")
    if compiler is None:
        raise input_error("ocp export-fmu: no C compiler (cc) on this machine; the FMUs' binaries are built with it")
    try:
        ctl, plant = device.module(VERB).components(cfg, name, args.controller)
    except (ValueError, KeyError) as err:
        raise input_error(f"{args.file}: {err}") from None
    try:
        with AtomicOutput(out) as tmp:
            write_fmu(ctl, tmp / files[0], __version__, compiler)
            write_fmu(plant, tmp / files[1], __version__, compiler)
            if not unconnected(ctl, plant):
                (tmp / files[2]).write_text(system_structure(ctl, plant, files[0], files[1]))
            (tmp / files[3]).write_text(readme(cfg, Path(args.file).name, ctl, plant, files))
    except OSError as err:
        raise input_error(f"--out {out}: cannot write ({err.strerror})") from None
    except RuntimeError as err:
        raise input_error(f"ocp export-fmu: {err}") from None
    print(f"controller: {len(ctl.inputs)} inputs, {len(ctl.outputs)} outputs, {len(ctl.parameters)} parameters, "
          f"period {ctl.period} s; plant: {len(plant.outputs)} outputs over "
          f"{(plant.table.shape[1] - 1) * plant.period:g} s")
    if unconnected(ctl, plant):
        print(f"no {files[2]}: the controller's motion prediction inputs have no source among the plant's outputs")
    print(f"wrote {out}/")
