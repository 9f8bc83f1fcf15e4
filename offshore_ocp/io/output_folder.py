"""The folder a verb writes into, checked before any work starts: a bad ``--out`` is refused in
one line naming the path, and the user's files are never touched."""
import os
import tempfile
from pathlib import Path

NAME_MAX = 255          # bytes of one path component on Linux, macOS and Windows file systems
PATH_MAX = 4096


def output_folder(out, default, names, problem_file=None):
    """``Path(out)`` (``default`` when out is None) checked for writing ``names`` into it.

    Raises ValueError("--out PATH: reason") for an empty path, a name too long, a path that
    exists and is not a folder (a file, a dangling link, a device), a path under a file, an
    ancestor that cannot be written (tried: a folder made there and removed), an output name
    that is a folder there, or an output that would replace the problem file.
    """
    if out is not None and not str(out).strip():
        raise ValueError("--out: an empty path; name a folder")
    path = Path(default if out is None else out)
    _check_length(path)
    if os.path.lexists(path):
        _check_existing(path, names)
    else:
        _check_creatable(path)
    if problem_file is not None:
        problem = Path(problem_file).resolve()
        for name in names:
            if (path / name).resolve() == problem:
                raise ValueError(f"--out {path}: {name} there is the problem file; it would be overwritten")
    return path


def _check_length(path):
    text = os.fsencode(str(path))
    if len(text) > PATH_MAX:
        raise ValueError(f"--out: a path of {len(text)} bytes, longer than {PATH_MAX}")
    for part in path.parts:
        if len(os.fsencode(part)) > NAME_MAX:
            raise ValueError(f"--out {path}: the name {part[:24]}... is longer than {NAME_MAX} bytes")


def _check_existing(path, names):
    if path.is_symlink() and not path.exists():
        raise ValueError(f"--out {path}: a symbolic link to nothing; name a folder")
    if not path.is_dir():
        raise ValueError(f"--out {path}: exists and is not a folder")
    if not os.access(path, os.W_OK | os.X_OK):
        raise ValueError(f"--out {path}: the folder cannot be written (permission denied)")
    _probe(path, path, "cannot write into it")
    for name in names:
        target = path / name
        if target.is_dir() or (os.path.lexists(target) and not target.is_file()):
            raise ValueError(f"--out {path}: {target} is not a regular file; the output {name} cannot "
                             "replace it")


def _check_creatable(path):
    """The nearest existing ancestor must be a folder this process can write into."""
    ancestor = path.absolute().parent
    while not os.path.lexists(ancestor):
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise ValueError(f"--out {path}: {ancestor} is a file, not a folder")
    if not os.access(ancestor, os.W_OK | os.X_OK):
        raise ValueError(f"--out {path}: cannot create it in {ancestor} (permission denied)")
    _probe(path, ancestor, f"cannot create it in {ancestor}")


def _probe(path, folder, what):
    """Make and remove a folder in ``folder``: the permission bits do not tell a pseudo file
    system (/proc, /sys), a read-only mount or a full disk, where root may 'write' anything."""
    try:
        os.rmdir(tempfile.mkdtemp(prefix=".ocp-probe-", dir=folder))
    except OSError as err:
        raise ValueError(f"--out {path}: {what} ({err.strerror or err})") from None
