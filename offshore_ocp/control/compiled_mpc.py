"""The compiled MPC step of ``ocp codegen`` loaded back into Python (CasADi's ``external``),
checked against the controller the problem file describes, and the record of a closed loop's
controller inputs that the generated ``replay`` program reads."""
import json
import tempfile
from pathlib import Path

import casadi as ca
import numpy as np

from ..input_file import InputFileError, read_input_text
from .codegen import LIBRARY, write_sources

#: a manifest is a few kB
MANIFEST_BYTES = 2**20
PHASES = ("start", "prepare", "feedback", "fallback", "limit")
RECORD_HEADER = "# offshore_ocp mpc record {nx} {nd} {N} {nu} {steps}"


def source_hash(rti, limit):
    """sha256 of the C that ``ocp codegen`` writes for this controller: equal exactly when
    the generated step is the same."""
    with tempfile.TemporaryDirectory() as tmp:
        return write_sources(rti, limit, tmp, {})


def load_compiled(out_dir, rti, limit):
    """The phases' Functions from ``out_dir``'s library, after checking that it was
    generated for this controller; ValueError naming the reason otherwise."""
    out = Path(out_dir)
    manifest_path, library = out / "manifest.json", out / LIBRARY
    if not manifest_path.is_file():
        raise ValueError(f"--compiled {out_dir}: no manifest.json (not written by ocp codegen)")
    try:
        manifest = json.loads(read_input_text(manifest_path, limit=MANIFEST_BYTES, what="manifest of ocp codegen"))
    except (InputFileError, json.JSONDecodeError, RecursionError):
        raise ValueError(f"--compiled {out_dir}: manifest.json cannot be read") from None
    if not isinstance(manifest, dict):
        raise ValueError(f"--compiled {out_dir}: manifest.json is no manifest of ocp codegen (not a mapping)")
    if not library.is_file():
        raise ValueError(f"--compiled {out_dir}: no {LIBRARY}; build it with make -C {out_dir} "
                         "(or ocp codegen --build)")
    if manifest.get("source_sha256") != source_hash(rti, limit):
        raise ValueError(f"--compiled {out_dir}: generated for another controller than this file's "
                         f"(problem {manifest.get('problem', '?')}); run ocp codegen again")
    return {name: ca.external(f"mpc_{name}", str(library.resolve())) for name in PHASES}


class ControllerRecord:
    """Each sample's controller input (x_hat carried over the delay, the motion over the
    horizon) and the command applied, for a horizon of ``layout``."""

    def __init__(self, layout):
        self.layout, self.rows = layout, []

    def append(self, x_hat, motion, command):
        self.rows.append(np.r_[x_hat, np.asarray(motion).ravel(order="F"), command])

    def write(self, path):
        """As text (into an output folder that is moved into place whole)."""
        L = self.layout
        header = RECORD_HEADER.format(nx=L.nx, nd=L.nd, N=L.N, nu=L.nu, steps=len(self.rows))
        np.savetxt(path, np.asarray(self.rows), fmt="%.17g", header=header[2:], comments="# ")
