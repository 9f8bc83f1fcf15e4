"""The store of finished operability cases: one JSON line per case, appended as it finishes.

A case is a pure function of the problem file's content, its own parameters and the code
that computes it, so its key is a hash of the three: the code is the toolkit's version and
a hash of its installed modules (:func:`code_identity`), so an upgraded or edited toolkit
computes its cases again instead of serving those of another code. A rerun of the same
command finds what was computed and runs only the missing cases, whatever the worker count
or the order. A line cut short by a killed process is not a case and is dropped on reading
(that case runs again). Each stored case records its provenance (versions, code hash,
worker, time).

A file of that name that is not a store (binary, another program's text, a store of
another format) is refused with its name before anything runs, and left as it is, even
with ``--fresh``.
"""
import functools
import hashlib
import json
import os
from datetime import datetime, timezone
from pathlib import Path

#: the format of a case line; a store of another format is no store of this code
FORMAT = "offshore_ocp operability case 2"
#: a store of 10^5 cases of about 1 kB each is 100 MB
STORE_BYTES = 512 * 2**20


class StoreError(ValueError):
    """A file where the store goes that is not a store: one line naming it."""


@functools.lru_cache(maxsize=1)
def code_identity():
    """{"offshore_ocp": version, "code_sha256": hash of the package's .py files}: computed
    once per process from the installed modules (their paths, sorted, and bytes)."""
    from ..version import __version__
    root = Path(__file__).resolve().parents[1]
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        digest.update(path.relative_to(root).as_posix().encode() + b"\0")
        digest.update(path.read_bytes() + b"\0")
    return {"offshore_ocp": __version__, "code_sha256": digest.hexdigest()}


def case_key(problem_text, parameters, code=None):
    """The hash of a problem file's content, a case's parameters (a JSON-able dict) and the
    code that computes it (default :func:`code_identity`)."""
    code = code_identity() if code is None else code
    blob = json.dumps({"problem": problem_text, "case": parameters, "code": code}, sort_keys=True,
                      separators=(",", ":"))
    return hashlib.sha256(blob.encode()).hexdigest()


def case_provenance(worker=None):
    """What produced a case: the toolkit's version and code hash, the worker, the time."""
    info = {**code_identity(), "format": FORMAT,
            "finished_utc": datetime.now(timezone.utc).isoformat(timespec="seconds")}
    if worker:
        info["worker"] = worker
    return info


class CaseStore:
    """Finished cases by key, kept in ``path`` (a JSON-lines file, made at the first case).

    Reading it raises StoreError when the file there is not a store; ``fresh`` forgets a
    store's cases (the file is emptied at the first case, never a file that is not a store).
    """

    def __init__(self, path, fresh=False):
        self.path = Path(path)
        cases = self._read()
        self._replace = fresh and os.path.lexists(self.path)
        self.cases = {} if fresh else cases

    def _refuse(self, reason):
        return StoreError(f"{self.path}: {reason}; it is not a store of ocp operability cases and is left as "
                          "it is: move it, or choose another --out")

    def _read(self):
        from ..input_file import InputFileError, decode_text, read_input_bytes
        if not os.path.lexists(self.path):
            return {}
        try:
            data = read_input_bytes(self.path, limit=STORE_BYTES, what="store of cases")
            text = decode_text(data)
        except InputFileError as err:
            raise self._refuse(err.reason) from None
        except ValueError as err:
            raise self._refuse(str(err)) from None
        lines = text.splitlines()
        cases = {}
        for number, line in enumerate(lines, start=1):
            record = _record(line)
            if record is None:
                if line.startswith('{"') and (number < len(lines) or not text.endswith("\n")):
                    continue                  # a case cut short while being written
                raise self._refuse(f"line {number} is no case")
            if record.get("format") == FORMAT:
                cases[record["key"]] = record     # a case of an older format is kept, not served
        return cases

    def __contains__(self, key):
        return key in self.cases

    def __len__(self):
        return len(self.cases)

    def add(self, key, record):
        """Append one finished case and make it durable before returning."""
        record = {**record, "key": key, "format": FORMAT}
        line = json.dumps(record, sort_keys=True, allow_nan=True) + "\n"
        self.path.parent.mkdir(parents=True, exist_ok=True)
        mode = "w+b" if self._replace else "a+b"
        self._replace = False
        with open(self.path, mode) as f:
            f.seek(0, os.SEEK_END)
            if f.tell():
                f.seek(-1, os.SEEK_END)
                if f.read(1) != b"\n":
                    line = "\n" + line           # after a cut line: start a line of its own
            f.write(line.encode("utf-8"))
            f.flush()
            os.fsync(f.fileno())
        self.cases[key] = record


def _record(line):
    """The case of a store line, or None if the line is none."""
    try:
        record = json.loads(line)
    except (json.JSONDecodeError, RecursionError):
        return None
    if not isinstance(record, dict) or not isinstance(record.get("key"), str):
        return None
    return record
