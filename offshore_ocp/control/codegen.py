"""C code of the real-time MPC step: the RTI's phases (``control/rti.py``) and the drives'
limiter as CasADi-generated C, a header of the controller's dimensions, a replay program
and a Makefile for the machine's C compiler.

What is written to DIR:

- ``mpc_step.c``, ``mpc_step.h``: mpc_start, mpc_prepare, mpc_feedback, mpc_fallback,
  mpc_limit (CasADi's calling convention: ``f(arg, res, iw, w, mem)``, ``f_work`` for the
  work sizes);
- ``mpc_dims.h``: NX, NU, ND, N, NW, NF and the model's fixed parameter values;
- ``replay.c``: reads a record of ``ocp simulate --record`` and prints the commands;
- ``Makefile``: ``libmpc_step.so`` (loaded by ``ocp simulate --compiled DIR``) and ``replay``;
- ``manifest.json``: what produced it (problem file and hash, versions, QP solver, dims).

hpipm, osqp and daqp are linked from the libraries CasADi's wheel ships (their headers are
in its ``include``); qrqp's code is self-contained.
"""
import hashlib
import json
import re
import shutil
import subprocess
from pathlib import Path

import casadi as ca

LIBRARY = "libmpc_step.so"
QP_LIBRARIES = {"hpipm": "-lhpipm -lblasfeo", "osqp": "-losqp", "daqp": "-ldaqp", "qrqp": ""}
CFLAGS = "-O2 -ffp-contract=off"      # no fused multiply-adds: the same rounding as CasADi's own build
REPLAY_SOURCE = Path(__file__).with_name("c") / "replay.c"

# hpipm's defaults (d_ocp_qp_ipm_arg_set_default, equal in every mode) for the fields of its
# argument struct that CasADi 3.8's generated code leaves unset: without them the solver
# reads whatever the stack holds (measured: max-iteration exits on QPs the plugin solves).
HPIPM_UNSET_FIELDS = {"dual_gap_max": "1e15", "lam0_min": "1e-9", "t0_min": "1e-9", "t0_init": "2",
                      "update_fact_exit": "1"}


def casadi_dir():
    return Path(ca.__file__).resolve().parent


def complete_hpipm_arguments(source):
    """The generated C with hpipm's unset argument fields given their defaults."""
    lines = "".join(f"  p.hpipm_options.{k} = {v};\n" for k, v in HPIPM_UNSET_FIELDS.items())
    patched, n = re.subn(r"(  p\.hpipm_options\.memsize = [^;]*;\n)", lambda m: m.group(1) + lines, source)
    if n == 0:
        raise RuntimeError("the generated hpipm code has no argument block to complete "
                           "(another CasADi version?)")
    return patched


def dims_header(rti):
    L = rti.layout
    values = ", ".join(f"{v:.17g}" for v in L.fixed_values) or "0"
    return "\n".join([
        "/* The controller's dimensions and fixed parameters, written by ocp codegen. */",
        "#ifndef MPC_DIMS_H", "#define MPC_DIMS_H",
        f"#define MPC_NX {L.nx}", f"#define MPC_NU {L.nu}", f"#define MPC_ND {L.nd}", f"#define MPC_N {L.N}",
        f"#define MPC_NW {L.nw}", f"#define MPC_NF {L.fixed_index.size}",
        f"#define MPC_FIXED_VALUES {{{values}}}", "#endif", ""])


def makefile(qp_solver):
    libs = QP_LIBRARIES[qp_solver]
    link = f"-L$(CASADI_DIR) {libs} -Wl,-rpath,$(CASADI_DIR)" if libs else ""
    include = "-I$(CASADI_DIR)/include" if libs else ""
    return "\n".join([
        "# Builds the generated MPC step with the machine's C compiler: make [CC=...] [CASADI_DIR=...]",
        f"CASADI_DIR ?= {casadi_dir()}", f"CFLAGS ?= {CFLAGS}", f"QP_INCLUDE = {include}", f"QP = {link}", "",
        f"all: {LIBRARY} replay", "",
        "mpc_step.o: mpc_step.c mpc_step.h",
        "\t$(CC) $(CFLAGS) -fPIC -c mpc_step.c -o $@ $(QP_INCLUDE)", "",
        f"{LIBRARY}: mpc_step.o",
        "\t$(CC) -shared mpc_step.o -o $@ $(QP) -lm", "",
        "replay: replay.c mpc_step.o mpc_dims.h",
        "\t$(CC) $(CFLAGS) replay.c mpc_step.o -o $@ $(QP) -lm", "",
        "clean:", f"\trm -f mpc_step.o {LIBRARY} replay", "", ".PHONY: all clean", ""])


def write_sources(rti, limit, out_dir, manifest):
    """The C sources of ``rti`` (a RealTimeIteration) and ``limit`` (Function (x, u) -> command)
    into ``out_dir`` (created; must not hold anything else), with ``manifest`` and the
    source's sha256 in manifest.json; returns the sha256."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    cg = ca.CodeGenerator("mpc_step.c", {"with_header": True})
    for name in ("start", "prepare", "feedback", "fallback"):
        cg.add(rti.functions[name])
    cg.add(limit)
    cg.generate(str(out) + "/")
    source = (out / "mpc_step.c").read_text()
    if rti.qp_solver == "hpipm":
        source = complete_hpipm_arguments(source)
        (out / "mpc_step.c").write_text(source)
    (out / "mpc_dims.h").write_text(dims_header(rti))
    shutil.copyfile(REPLAY_SOURCE, out / "replay.c")
    (out / "Makefile").write_text(makefile(rti.qp_solver))
    sha = hashlib.sha256(source.encode()).hexdigest()
    manifest = {**manifest, "qp_solver": rti.qp_solver, "source_sha256": sha}
    (out / "manifest.json").write_text(json.dumps(manifest, indent=2) + "\n")
    return sha


def build(out_dir, compiler="cc"):
    """Compile what :func:`write_sources` wrote, as the Makefile does, without make."""
    out = Path(out_dir)
    qp = json.loads((out / "manifest.json").read_text())["qp_solver"]
    libs = QP_LIBRARIES[qp].split()
    cas = casadi_dir()
    include = [f"-I{cas}/include"] if libs else []
    link = [f"-L{cas}", *libs, f"-Wl,-rpath,{cas}"] if libs else []
    flags = CFLAGS.split()
    for cmd in ([compiler, *flags, "-fPIC", "-c", "mpc_step.c", "-o", "mpc_step.o", *include],
                [compiler, "-shared", "mpc_step.o", "-o", LIBRARY, *link, "-lm"],
                [compiler, *flags, "replay.c", "mpc_step.o", "-o", "replay", *link, "-lm"]):
        done = subprocess.run(cmd, cwd=out, capture_output=True, text=True)
        if done.returncode:
            raise RuntimeError(f"{' '.join(cmd)} failed: {done.stderr.strip().splitlines()[-1:]}")
