"""CasADi Functions compiled to shared libraries once, and loaded again from a disk cache.

CasADi's own ``jit`` compiles a Function, and every derivative it is asked for, again in
every process. :func:`compile_cached` generates the Function's C code, compiles it with
the system C compiler into ``<cache>/<key>.so`` and loads it with ``ca.external``; the next
process with the same Function only loads it.

The key is the sha256 of the generated C, the compiler (its command and what ``cc -v``
says of itself, the target included), the flags, the build command and CasADi's version:

- the C code holds every expression, the Function's name and its input/output names and
  sparsities: a changed model is a different entry, never a stale hit, without tracking
  what the model was built from;
- the compiler and the flags are in it so that -O1 and -O3 builds, or builds of two
  compilers (or two machines sharing a home folder), do not stand in for one another;
- CasADi's version, since the generated code calls CasADi's calling convention.

An entry is written under a temporary name in the cache folder and moved into place with
``os.replace`` (atomic): two processes building one entry at once each write their own
file and the last rename wins, and an interrupted build leaves no half file under the
entry's name (at most a ``.build-*`` folder if the process is killed). Each entry ends in
the sha256 of the bytes before it (the loader ignores bytes after the ELF contents): a
truncated or damaged entry is detected before loading it (loading a truncated library
can kill the process with SIGBUS) and built again, as is an entry that fails to load.

The cache folder: ``$OFFSHORE_OCP_CACHE``, else ``$XDG_CACHE_HOME/offshore_ocp/compiled``,
else ``~/.cache/offshore_ocp/compiled``; if it cannot be created or written, a temporary
folder of this process (removed at exit), and ``CompiledFunction.fallback`` says so.
Clearing the cache is deleting the folder.

The compiled Function offers no derivatives: asking for one (``jacobian``, ``forward``,
``reverse``, or AD through a graph that calls it) raises RuntimeError "Derivatives cannot
be calculated for <name>" (CasADi does not fall back on finite differences unless
``enable_fd`` is set). Compile the derivative Functions themselves.
"""
import atexit
import hashlib
import os
import shlex
import shutil
import subprocess
import tempfile
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import casadi as ca

from ..cache_folder import cache_root, named_root

DEFAULT_FLAGS = ("-O1",)
BUILD = ("-shared", "-fPIC")          # with the flags before, the source and output after, -lm last
CODEGEN_OPTIONS = {"with_header": False, "casadi_real": "double"}
KEY_FORMAT = "1"                      # bump when the build or the entry's layout changes
SEAL = hashlib.sha256().digest_size   # bytes of the trailing digest


class CompilerNotFound(RuntimeError):
    """No C compiler on PATH."""


class CompileError(RuntimeError):
    """The C compiler failed on the generated code."""


@dataclass(frozen=True)
class CompiledFunction:
    """What :func:`compile_cached` returns: the loaded ``function``, its library ``path``,
    whether it was a cache ``hit`` (nothing compiled), and whether the cache was the
    ``fallback`` temporary folder (the configured one is not writable)."""
    function: ca.Function
    path: Path
    hit: bool
    fallback: bool


def compiled(function, flags=DEFAULT_FLAGS):
    """``function`` compiled (or loaded from the cache): a Function of the same name,
    inputs, outputs and sparsities, without derivatives."""
    return compile_cached(function, flags).function


def compile_cached(function, flags=DEFAULT_FLAGS):
    """``function`` loaded from the cache, compiled into it first if absent or damaged."""
    flags = _flags(flags)
    compiler = find_compiler()
    source = c_source(function)
    folder, fallback = cache_folder()
    path = folder / f"{cache_key(source, compiler, flags)}.so"
    loaded = _load_entry(function.name(), path)
    if loaded is not None:
        return CompiledFunction(loaded, path, True, fallback)
    _build(source, compiler, flags, path)
    return CompiledFunction(ca.external(function.name(), str(path)), path, False, fallback)


def entry_path(function, flags=DEFAULT_FLAGS):
    """Where :func:`compile_cached` keeps ``function`` built with ``flags`` (nothing built)."""
    return cache_folder()[0] / f"{cache_key(c_source(function), find_compiler(), _flags(flags))}.so"


def _flags(flags):
    """A tuple of arguments; a string is split as a shell would ("-O3 -march=native")."""
    return tuple(shlex.split(flags) if isinstance(flags, str) else flags)


def c_source(function):
    """The C code of ``function`` alone, as a shared library's source."""
    cg = ca.CodeGenerator(f"{function.name()}.c", CODEGEN_OPTIONS)
    cg.add(function)
    return cg.dump()


def cache_key(source, compiler, flags):
    """sha256 (hex) of what the library depends on (module docstring)."""
    parts = (KEY_FORMAT, ca.__version__, *compiler, compiler_identity(compiler), *flags, "|", *BUILD, source)
    return hashlib.sha256("\0".join(parts).encode()).hexdigest()


# ---- the compiler ------------------------------------------------------------------
def find_compiler():
    """The C compiler's command (a tuple): ``$CC`` if set (it may hold arguments, as
    "ccache gcc"), else ``cc`` or ``gcc`` on PATH; CompilerNotFound otherwise."""
    wanted = os.environ.get("CC", "").strip()
    for candidate in [wanted] if wanted else ["cc", "gcc"]:
        argv = shlex.split(candidate)
        found = shutil.which(argv[0])
        if found:
            return (found, *argv[1:])
    looked = f"$CC={wanted!r}" if wanted else "$CC (unset), cc and gcc"
    raise CompilerNotFound(f"no C compiler to build CasADi functions: looked for {looked} on PATH")


@cache
def compiler_identity(compiler):
    """What ``compiler -v`` prints (version, target, configuration); once per process."""
    try:
        done = subprocess.run([*compiler, "-v"], capture_output=True, text=True, timeout=60)
    except (OSError, subprocess.TimeoutExpired):
        return ""
    return done.stdout + done.stderr


# ---- the cache folder --------------------------------------------------------------
def configured_folder():
    """The cache folder the environment asks for (module docstring); not created."""
    return named_root() or cache_root() / "compiled"


def cache_folder():
    """(folder, fallback): the configured folder, created, if a file can be written in it;
    else this process's temporary folder and True."""
    folder = configured_folder().absolute()     # ca.external searches its own paths for relative ones
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=folder):
            pass
        return folder, False
    except OSError:
        return _process_folder(), True


@cache
def _process_folder():
    folder = Path(tempfile.mkdtemp(prefix="offshore_ocp_compiled_"))
    atexit.register(shutil.rmtree, folder, True)
    return folder


# ---- entries -----------------------------------------------------------------------
def _load_entry(name, path):
    """The Function in the entry at ``path``; None if absent, damaged or not loadable (it
    is then built again and replaced)."""
    try:
        data = path.read_bytes()
    except OSError:
        return None
    if len(data) <= SEAL or hashlib.sha256(data[:-SEAL]).digest() != data[-SEAL:]:
        return None
    try:
        return ca.external(name, str(path))
    except RuntimeError:
        return None


def _build(source, compiler, flags, path):
    """Compile ``source`` into the entry ``path``: built and sealed in a temporary folder
    beside it, then renamed into place."""
    with tempfile.TemporaryDirectory(prefix=".build-", dir=path.parent) as build:
        library = Path(build) / path.name
        (Path(build) / "function.c").write_text(source)
        command = [*compiler, *flags, *BUILD, "function.c", "-o", library.name, "-lm"]
        done = subprocess.run(command, cwd=build, capture_output=True, text=True)
        if done.returncode:
            last = (done.stderr.strip().splitlines() or ["(no message)"])[-1]
            raise CompileError(f"{shlex.join(command)} failed ({done.returncode}): {last}")
        data = library.read_bytes()
        library.write_bytes(data + hashlib.sha256(data).digest())
        os.replace(library, path)
