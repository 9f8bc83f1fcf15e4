"""An operability study: every (controller, heading, Tp) column searched for its limiting Hs.

The columns advance together in rounds: each round runs the cells every unfinished column
asks for (all seeds of each), as one set of tasks, then tells each column which of its
cells passed. A cell passes when every realisation passes every criterion (a case that
failed to run does not pass). Finished cases are kept in a :class:`CaseStore` as they
arrive, so a rerun computes only what is missing.
"""
import json
import math
import time
from dataclasses import dataclass, field

from ..analysis.cases import cell_cases
from .criteria import Criterion, check
from .executors import batches
from .search import column_search
from .store import case_key, code_identity


def criteria_of(block):
    return [Criterion(name, c.min, c.max) for name, c in block.criteria.items()]


def problem_identity(cfg):
    """What a case's numbers depend on besides its own parameters: the whole problem except
    the study's grid, criteria, search and scatter (changing a criterion reuses every case),
    and the weather windows (read from the finished study)."""
    op = cfg.operability
    data = cfg.model_dump(mode="json", exclude={"operability", "windows"})
    data["operability"] = {"duration_s": op.duration_s, "mpm_duration_s": op.mpm_duration_s}
    return json.dumps(data, sort_keys=True)


@dataclass
class StudyRun:
    """The outcome: every case's record by case, each column's search, counts and times."""

    records: dict = field(default_factory=dict)        # Case -> record
    searches: dict = field(default_factory=dict)       # column -> ColumnSearch
    computed: int = 0
    reused: int = 0
    wall_time_s: float = 0.0
    rounds: int = 0


def judge(record, criteria):
    """(passed, failed criteria) of a stored record."""
    if record.get("error"):
        return False, ["error"]
    return check(record["statistics"], criteria)


def _estimate_total(op, columns):
    """Cases the study will run at most (bisect: ceil(log2(n + 1)) cells a column)."""
    per_column = len(op.hs_m) if op.search == "grid" else math.ceil(math.log2(len(op.hs_m) + 1))
    return len(columns) * per_column * len(op.seeds)


def _run_round(cfg, device, executor, store, run, cases, identity, progress):
    """Run the cases of one round that the store does not hold, keeping each as it finishes."""
    keys = {case: case_key(identity, case.parameters()) for case in cases}
    missing = [case for case in cases if keys[case] not in store]
    for case in cases:
        if keys[case] in store:
            run.records[case] = store.cases[keys[case]]
    run.reused += len(cases) - len(missing)
    if progress is not None:
        progress.update(len(cases) - len(missing))

    def on_done(case, record):
        record = {**record, "case": case.parameters()}
        other = _other_code(record)
        if other is None:
            store.add(keys[case], record)
        else:                   # a worker of another toolkit: its numbers are not this code's
            record.update(statistics={}, error=other)
        run.records[case] = record
        run.computed += 1
        if progress is not None:
            progress.update(1)

    compiled = device.module("operability").COMPILED
    executor.run(device.name, cfg, batches(missing, compiled, executor.workers), on_done)


def _other_code(record):
    """Why a record from a worker cannot be stored under this code's key, or None."""
    theirs, ours = record.get("provenance") or {}, code_identity()
    if theirs.get("code_sha256") == ours["code_sha256"]:
        return None
    return (f"computed by offshore_ocp {theirs.get('offshore_ocp', '?')} (code {str(theirs.get('code_sha256'))[:12]}) "
            f"on {record.get('worker') or 'a worker'}, not this toolkit's {ours['offshore_ocp']} (code "
            f"{ours['code_sha256'][:12]}): install the same offshore_ocp on the cluster")


def run_study(cfg, device, executor, store, progress=None):
    """Search every column of ``cfg.operability`` on ``executor``; ``progress`` (a tqdm-like
    bar or None) is told of each case done and of the estimated total."""
    op = cfg.operability
    identity, criteria = problem_identity(cfg), criteria_of(op)
    columns = [(c, float(h), float(t)) for c in op.controllers for h in op.headings_deg for t in op.tp_s]
    searches = {col: column_search(op.hs_m, op.search) for col in columns}
    requests = {col: next(gen) for col, gen in searches.items()}
    run = StudyRun()
    start = time.perf_counter()
    if progress is not None:
        progress.total = _estimate_total(op, columns)
        progress.refresh()
    while requests:
        run.rounds += 1
        cases = [case for col, hss in requests.items() for hs in hss for case in cell_cases((*col, hs), op.seeds)]
        _run_round(cfg, device, executor, store, run, cases, identity, progress)
        answered = {}
        for col, hss in requests.items():
            verdict = {hs: all(judge(run.records[c], criteria)[0] for c in cell_cases((*col, hs), op.seeds))
                       for hs in hss}
            try:
                answered[col] = searches[col].send(verdict)
            except StopIteration as stop:
                run.searches[col] = stop.value
        requests = answered
    if progress is not None:
        progress.total = progress.n
        progress.refresh()
    run.wall_time_s = time.perf_counter() - start
    return run
