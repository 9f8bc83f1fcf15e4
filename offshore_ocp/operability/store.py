"""The store of finished operability cases: one JSON line per case, appended as it finishes.

A case is a pure function of the problem file's content and its own parameters, so its key
is a hash of both: a rerun of the same command finds what was computed and runs only the
missing cases, whatever the worker count or the order. A line cut short by a killed process
is not a case and is dropped on reading (that case runs again).
"""
import hashlib
import json
import os
from pathlib import Path


def case_key(problem_text, parameters):
    """The hash of a problem file's content and a case's parameters (a JSON-able dict)."""
    blob = json.dumps({"problem": problem_text, "case": parameters}, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(blob.encode()).hexdigest()


class CaseStore:
    """Finished cases by key, kept in ``path`` (a JSON-lines file)."""

    def __init__(self, path, fresh=False):
        self.path = Path(path)
        if fresh and self.path.exists():
            self.path.unlink()
        self.cases = self._read()

    def _read(self):
        if not self.path.exists():
            return {}
        cases = {}
        for line in self.path.read_text(encoding="utf-8").splitlines():
            try:
                record = json.loads(line)
            except json.JSONDecodeError:
                continue                      # cut short while being written
            if isinstance(record, dict) and "key" in record:
                cases[record["key"]] = record
        return cases

    def __contains__(self, key):
        return key in self.cases

    def __len__(self):
        return len(self.cases)

    def add(self, key, record):
        """Append one finished case and make it durable before returning."""
        record = {**record, "key": key}
        line = json.dumps(record, sort_keys=True, allow_nan=True) + "\n"
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with open(self.path, "a+b") as f:
            f.seek(0, os.SEEK_END)
            if f.tell():
                f.seek(-1, os.SEEK_END)
                if f.read(1) != b"\n":
                    line = "\n" + line           # after a cut line: start a line of its own
            f.write(line.encode("utf-8"))
            f.flush()
            os.fsync(f.fileno())
        self.cases[key] = record
