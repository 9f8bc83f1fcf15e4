"""A finished operability study read back for ``ocp windows``, and the check that it is a
study of the same problem.

The study's ``operability.json`` holds the problem it ran (``problem``, the schema's full
dump) and the hash of its file. The same file hash is the same problem. Otherwise (the file
was edited since, or the schema gained keys) the two dumps are compared key by key, as
dotted paths: every key in both must hold the same value, leaving out the keys that cannot
change the limiting Hs table (``windows``, ``operability.scatter``, ``operability.alpha_factor``).
A key in one dump only (a key added to the schema since, or renamed) cannot be compared; the
windows' provenance lists them.
"""
import hashlib
import json
import os
from pathlib import Path

from ..input_file import InputFileError, read_input_text

NOT_COMPARED = ("windows", "operability.scatter", "operability.alpha_factor")
NEEDED = ("controllers", "headings_deg", "tp_s", "limiting_hs_m", "problem", "provenance")
LISTS = ("controllers", "headings_deg", "tp_s")
#: a study's summary of 10^4 cells is a few MB
SUMMARY_BYTES = 256 * 2**20


class StudyError(ValueError):
    """Not a finished study of this problem; one line."""


def flatten(data, prefix=""):
    """{dotted path: value} of nested dicts (lists are values)."""
    out = {}
    for key, value in data.items():
        path = f"{prefix}{key}"
        if isinstance(value, dict) and value:
            out.update(flatten(value, path + "."))
        else:
            out[path] = value
    return out


def _skipped(path):
    return any(path == k or path.startswith(k + ".") for k in NOT_COMPARED)


def read_study(folder, cfg, problem_file):
    """(summary, comparison) of the finished study in ``folder`` for ``cfg``; StudyError if it
    is none or is another problem's."""
    folder = Path(folder)
    path = folder / "operability.json"
    if not folder.is_dir():
        raise StudyError(f"--study {folder}: no such folder (run ocp operability {problem_file} first)")
    if not os.path.lexists(path):
        raise StudyError(f"--study {folder}: no operability.json there: not a finished study (run ocp "
                         f"operability {problem_file} --out {folder})")
    try:
        summary = json.loads(read_input_text(path, limit=SUMMARY_BYTES, what="operability.json of a study"))
    except InputFileError as err:
        raise StudyError(f"--study {folder}: operability.json: {err.reason}") from None
    except (json.JSONDecodeError, RecursionError) as err:
        raise StudyError(f"--study {folder}: operability.json cannot be read ({type(err).__name__})") from None
    missing = [k for k in NEEDED if not isinstance(summary, dict) or k not in summary]
    if missing:
        raise StudyError(f"--study {folder}: operability.json has no {missing[0]}: not a finished study")
    wrong = [k for k in NEEDED if not isinstance(summary[k], list if k in LISTS else dict)]
    if wrong:
        kind = "a list" if wrong[0] in LISTS else "a block"
        raise StudyError(f"--study {folder}: operability.json: {wrong[0]} is not {kind}: not a finished study")
    return summary, compare(summary, cfg, problem_file, folder)


def compare(summary, cfg, problem_file, folder):
    """How the study's problem was found to be this one; StudyError naming the first key that differs."""
    try:
        digest = hashlib.sha256(Path(problem_file).read_bytes()).hexdigest()
    except OSError:
        digest = None
    if digest is not None and digest == summary["provenance"].get("problem_sha256"):
        return {"rule": "same problem file hash", "problem_sha256": digest, "keys_not_compared": []}
    theirs = {k: v for k, v in flatten(summary["problem"]).items() if not _skipped(k)}
    ours = {k: v for k, v in flatten(cfg.model_dump(mode="json")).items() if not _skipped(k)}
    for key in sorted(set(theirs) & set(ours)):
        if theirs[key] != ours[key]:
            raise StudyError(f"--study {folder}: not a study of this problem: {key} is {theirs[key]!r} there, "
                             f"{ours[key]!r} in {problem_file}")
    return {"rule": "every key in both problems equal (the file differs from the study's: "
                    f"{summary['provenance'].get('problem_sha256')} there, {digest} here)",
            "problem_sha256": digest, "keys_not_compared": sorted(set(theirs) ^ set(ours))}
