"""Where operability cases run: in this process, or on Dask (a local cluster or an existing one).

A task is a batch of cases of one controller; :func:`evaluate` runs it on a worker and
returns one record per case. Batching only changes how many cases share a call: a case's
numbers do not depend on its batch (``analysis/cases.py``).
"""
import math
import os
import socket
import time

from ..devices import REGISTRY
from .store import case_provenance


def worker_name():
    return f"{socket.gethostname()}:{os.getpid()}"


def evaluate(device, cfg, cases):
    """[(case, record)] of one batch: the device's statistics, or its error, the wall time
    per case (a batch's time shared out), the worker that ran it and the provenance of the
    code that did (:func:`~.store.case_provenance`, taken on the worker)."""
    start = time.perf_counter()
    module = REGISTRY[device].module("operability")
    try:
        results = module.run_cases(cfg, cases)
    except (RuntimeError, FloatingPointError, ValueError, ArithmeticError) as err:
        text = str(err).splitlines()[0] if str(err) else type(err).__name__
        results = [{"error": text} for _ in cases]
    share = (time.perf_counter() - start) / len(cases)
    name = worker_name()
    out = []
    for case, result in zip(cases, results):
        record = {"statistics": {k: v for k, v in result.items() if k not in ("error", "run_time_s")},
                  "error": result.get("error"), "wall_time_s": result.get("run_time_s", share), "worker": name,
                  "provenance": case_provenance(name)}
        out.append((case, record))
    return out


def batches(cases, compiled, workers, largest=16):
    """Tasks for a list of cases: the compiled controllers' cases in batches (enough of them
    to keep every worker busy, at most ``largest`` cases each), the others one per task."""
    by_controller = {}
    for case in cases:
        by_controller.setdefault(case.controller, []).append(case)
    tasks = []
    for controller, group in sorted(by_controller.items()):
        if controller in compiled:
            size = max(1, min(largest, math.ceil(len(group) / (2 * max(workers, 1)))))
            tasks += [group[i:i + size] for i in range(0, len(group), size)]
        else:
            tasks += [[c] for c in group]
    return tasks


#: the loggers of the local cluster's scheduler, which runs in this process
QUIET_LOGGERS = ("distributed", "distributed.scheduler", "distributed.core", "distributed.nanny",
                 "distributed.deploy.spec", "distributed.batched")

#: the scheduler's web routes without ``--dashboard``: the health check only (its info pages
#: would show the study's workers and logs as the dashboard does)
QUIET_ROUTES = ["distributed.http.health"]


def local_cluster(n, dashboard=False):
    """A LocalCluster of ``n`` single-threaded worker processes on 127.0.0.1. Every socket
    it opens is on the loopback: the scheduler's web server on a free port of 127.0.0.1,
    serving the dashboard when asked, else the health check only. The workers start with
    SIGINT ignored (a disposition a spawned process keeps, and Python leaves as it finds it)."""
    import logging
    import signal
    import warnings

    import dask
    from dask.distributed import LocalCluster
    routes = dask.config.get("distributed.scheduler.http.routes") if dashboard else QUIET_ROUTES
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        with warnings.catch_warnings(), dask.config.set({"distributed.scheduler.http.routes": routes}):
            warnings.simplefilter("ignore")     # e.g. "port in use": not the user's business
            return LocalCluster(n_workers=n, threads_per_worker=1, processes=True, host="127.0.0.1",
                                dashboard_address="127.0.0.1:0", worker_dashboard_address=None,
                                scheduler_kwargs={"dashboard": bool(dashboard)}, silence_logs=logging.ERROR)
    finally:
        signal.signal(signal.SIGINT, previous)


class SerialExecutor:
    """Every case in this process, one batch after another (no Dask)."""

    workers = 0
    description = "this process (serial)"

    def run(self, device, cfg, tasks, on_done):
        for batch in tasks:
            for case, record in evaluate(device, cfg, batch):
                on_done(case, record)

    def close(self):
        pass


class DaskExecutor:
    """Cases on Dask: a LocalCluster of ``workers`` processes (one thread each), or the
    cluster whose scheduler is at ``scheduler`` (``tcp://host:8786``). A worker lost
    mid-task has its task rerun elsewhere by the scheduler; ``retries`` more for a task
    that raised.

    The local cluster listens on the loopback only (scheduler, workers and, with
    ``dashboard``, the dashboard on a free port of 127.0.0.1; without it no dashboard). Its
    worker processes ignore SIGINT: a Ctrl-C at a terminal reaches the whole process group,
    and the workers are shut down by this process, which tells the user in one line."""

    def __init__(self, workers=None, scheduler=None, retries=2, dashboard=False):
        from dask.distributed import Client

        self.retries = int(retries)
        self.cluster, self._problem = None, None
        self.dashboard = bool(dashboard) and not scheduler
        if scheduler:
            self.client = Client(scheduler, timeout="10s")
            self.description = f"the Dask scheduler at {scheduler}"
        else:
            n = int(workers or os.cpu_count() or 1)
            self.cluster = local_cluster(n, dashboard)
            self.client = Client(self.cluster)
            self.description = f"a local Dask cluster of {n} worker processes"
        self.workers = len(self.client.scheduler_info()["workers"])

    @property
    def dashboard_link(self):
        if self.cluster is None or not self.dashboard:
            return None
        return getattr(self.cluster, "dashboard_link", None)

    def run(self, device, cfg, tasks, on_done):
        from dask.distributed import as_completed

        if not tasks:
            return
        if self._problem is None or self._problem[0] is not cfg:     # sent once, kept for every round
            self._problem = (cfg, self.client.scatter(cfg, broadcast=True))
        scattered = self._problem[1]
        futures = {self.client.submit(evaluate, device, scattered, batch, pure=False, retries=self.retries): batch
                   for batch in tasks}
        finished = False
        try:
            for future in as_completed(futures):
                try:
                    done = future.result()
                except Exception as err:    # the task's workers kept dying: its cases failed
                    reason = f"lost on the cluster ({type(err).__name__}: {str(err).splitlines()[0][:200]})"
                    done = [(c, {"statistics": {}, "error": reason, "wall_time_s": math.nan, "worker": ""})
                            for c in futures[future]]
                for case, record in done:
                    on_done(case, record)
            finished = True
        finally:
            if not finished:                # interrupted: stop what is still queued
                self.client.cancel(list(futures))

    def close(self):
        """Close the client and the local cluster. Its scheduler (in this process) logs the
        scattered problem lost with the workers as an error; here that is the shutdown asked
        for, so the scheduler's loggers are held at CRITICAL while it closes."""
        import logging
        if self.cluster is None:
            self.client.close()
            return
        loggers = [logging.getLogger(name) for name in QUIET_LOGGERS]
        levels = [logger.level for logger in loggers]
        for logger in loggers:
            logger.setLevel(logging.CRITICAL)
        try:
            self.client.close()
            self.cluster.close()
        finally:
            for logger, level in zip(loggers, levels):
                logger.setLevel(level)
