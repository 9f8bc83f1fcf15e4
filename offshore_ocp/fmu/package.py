"""A :class:`~offshore_ocp.fmu.component.Component` as an FMU archive: modelDescription.xml,
``sources/`` (the FMI wrapper ``c/fmu.c``, CasADi's generated functions, the header of the
component's dimensions and variables, the table, the FMI 2.0 headers and their licence) and
``binaries/<platform>/<identifier>.so`` built from them with the machine's C compiler."""
import hashlib
import platform
import shutil
import subprocess
import tempfile
import uuid
import zipfile
from pathlib import Path

import casadi as ca
import numpy as np

from ..control.codegen import casadi_dir, complete_hpipm_arguments
from .model_description import model_description

C_DIR = Path(__file__).with_name("c")
HEADERS = ("fmi2Functions.h", "fmi2FunctionTypes.h", "fmi2TypesPlatform.h")
# no fused multiply-adds: the rounding of CasADi's own evaluation; only the fmi2 functions exported
CFLAGS = ("-O2", "-ffp-contract=off", "-fPIC", "-fvisibility=hidden")
SOURCES = ("fmu.c", "fmu_functions.c", "fmu_table.c")
PLATFORMS = {("Linux", "x86_64"): ("linux64", ".so"), ("Linux", "aarch64"): ("linux64", ".so"),
             ("Darwin", "x86_64"): ("darwin64", ".dylib"), ("Darwin", "arm64"): ("darwin64", ".dylib")}


def hpipm_link():
    """The compiler's arguments that link hpipm and BLASFEO from CasADi's installed wheel."""
    cas = casadi_dir()
    return (f"-I{cas}/include", f"-L{cas}", "-lhpipm", "-lblasfeo", f"-Wl,-rpath,{cas}")


def binary_platform():
    """(FMI platform folder, library suffix) of this machine; ValueError elsewhere."""
    key = (platform.system(), platform.machine())
    if key not in PLATFORMS:
        raise ValueError(f"this machine ({key[0]} {key[1]}): no FMI 2.0 platform folder for it; "
                         "the sources can be built on one")
    return PLATFORMS[key]


def _array(values):
    values = np.asarray(values, float).ravel()
    if values.size == 0:
        return "{0}"
    text = ["INFINITY" if v == np.inf else "-INFINITY" if v == -np.inf else f"{v:.17g}" for v in values]
    return "{" + ", ".join(text) + "}"


def _header(c, guid):
    n_rows, n_cols = (0, 0) if c.table is None else c.table.shape
    names = "{" + ", ".join(f'"{v.name}"' for v in c.variables) + "}"
    lines = ["/* The component's dimensions and variables, written by ocp export-fmu. */",
             "#ifndef FMU_MODEL_H", "#define FMU_MODEL_H",
             f'#define MODEL_IDENTIFIER "{c.identifier}"', f'#define MODEL_GUID "{guid}"',
             f"#define N_IN {len(c.inputs)}", f"#define N_OUT {len(c.outputs)}", f"#define N_PAR {len(c.parameters)}",
             f"#define N_STATE {c.n_state}", f"#define PERIOD {c.period:.17g}",
             f"#define TABLE_ROWS {n_rows}", f"#define TABLE_COLS {n_cols}",
             f"#define IN_START {_array([v.start for v in c.inputs])}",
             f"#define PAR_START {_array([v.start for v in c.parameters])}",
             f"#define VARIABLE_NAMES {names}",
             f"#define VARIABLE_MIN {_array([v.min for v in c.variables])}",
             f"#define VARIABLE_MAX {_array([v.max for v in c.variables])}"]
    for phase in ("init", "step"):
        f, P = f"{c.identifier}_{phase}", f"FMU_{phase.upper()}"
        lines += [f"#define {P} {f}", f"#define {P}_WORK {f}_work", f"#define {P}_INCREF() {f}_incref()",
                  f"#define {P}_DECREF() {f}_decref()", f"#define {P}_CHECKOUT() {f}_checkout()",
                  f"#define {P}_RELEASE(m) {f}_release(m)"]
    lines += ["extern const double FMU_TABLE[];", "#endif", ""]
    return "\n".join(lines)


def _table(c):
    values = np.zeros(1) if c.table is None else np.asarray(c.table, float).ravel(order="F")
    body = ",\n".join(", ".join(f"{v:.17g}" for v in values[i:i + 8]) for i in range(0, values.size, 8))
    return ("/* The component's table, column by column (one column per period), written by ocp export-fmu. */\n"
            f"const double FMU_TABLE[] = {{\n{body}\n}};\n")


def write_sources(c, folder):
    """The C sources of ``c`` into ``folder``; returns the FMU's guid (from their content)."""
    c.check()
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    cg = ca.CodeGenerator("fmu_functions.c", {"with_header": True})
    cg.add(c.init)
    cg.add(c.step)
    cg.generate(str(folder) + "/")
    if c.notes.get("qp_solver") == "hpipm":
        generated = folder / "fmu_functions.c"
        generated.write_text(complete_hpipm_arguments(generated.read_text()))
    (folder / "fmu_table.c").write_text(_table(c))
    for name in HEADERS:
        shutil.copyfile(C_DIR / "fmi2" / name, folder / name)
    shutil.copyfile(C_DIR / "fmi2" / "LICENSE.txt", folder / "LICENSE_fmi2_headers.txt")
    shutil.copyfile(C_DIR / "fmu.c", folder / "fmu.c")
    digest = hashlib.sha256()
    for name in ("fmu.c", "fmu_functions.c", "fmu_table.c"):
        digest.update((folder / name).read_bytes())
    digest.update(_header(c, "").encode())
    guid = "{" + str(uuid.UUID(digest.hexdigest()[:32])) + "}"
    (folder / "fmu_model.h").write_text(_header(c, guid))
    return guid


def build(c, sources, binary, compiler="cc"):
    """The shared library of the FMU from ``sources`` into ``binary``."""
    cmd = [compiler, *CFLAGS, "-shared", *[str(Path(sources) / s) for s in SOURCES], f"-I{sources}",
           "-o", str(binary), *c.link, "-lm"]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode:
        last = done.stderr.strip().splitlines()[-1:] or ["(no message)"]
        raise RuntimeError(f"{compiler} failed building {c.identifier}: {last[0]}")


def write_fmu(c, path, version, compiler="cc"):
    """The FMU archive of ``c`` at ``path`` (built with ``compiler``); returns its guid."""
    folder, suffix = binary_platform()
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        guid = write_sources(c, root / "sources")
        sources = sorted(p.name for p in (root / "sources").iterdir() if p.suffix == ".c")
        (root / "modelDescription.xml").write_text(model_description(c, guid, version, sources))
        (root / "binaries" / folder).mkdir(parents=True)
        build(c, root / "sources", root / "binaries" / folder / f"{c.identifier}{suffix}", compiler)
        with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
            for f in sorted(root.rglob("*")):
                if f.is_file():
                    z.write(f, f.relative_to(root).as_posix())
    return guid
