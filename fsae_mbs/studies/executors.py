"""Where cases run: a local pool of worker processes, or a Dask distributed cluster.

Both take :class:`~fsae_mbs.studies.cases.CaseTask` items and yield
:class:`~fsae_mbs.studies.cases.CaseRecord` items as cases finish (in finishing order),
so the runner stores each at once. Both enforce the per-case time limit and turn a
worker that dies into a rerun or, after ``retries`` reruns, an error record.

The local pool runs the cases in processes forked from a server process that has imported
the package once (``multiprocessing`` "forkserver"), one case a process for the events
and a few for the fast lap: a case that hangs is killed at its time limit without
taking the pool down, memory never accumulates over more than a few cases, and
starting a process costs a fork, not an interpreter start.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import time
from collections import deque
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from multiprocessing.connection import wait

from fsae_mbs.errors import require_extra
from fsae_mbs.studies.cases import CaseRecord, CaseTask, evaluate

#: Modules the fork server imports once, so that each case starts warm: always, and by
#: the kind of analysis the cases run.
PRELOAD = ("fsae_mbs.studies.cases", "fsae_mbs.vehicle.folder", "fsae_mbs.tyre")
PRELOAD_BY_KIND = {
    "event": ("fsae_mbs.events.registry", "fsae_mbs.mbs.simulation", "fsae_mbs.mbs._exudyn"),
    "lap": (
        "fsae_mbs.lapsim.lap",
        "fsae_mbs.lapsim.envelope",
        "fsae_mbs.lapsim.channels",
        "fsae_mbs.lapsim.plots",
        "fsae_mbs.kinematics",
        "fsae_mbs.track",
    ),
    "ocp": ("fsae_mbs.ocp.problem", "fsae_mbs.track"),
}
PRELOAD_BY_KIND["events"] = PRELOAD_BY_KIND["event"]  # the same models, several a case
_POLL_S = 0.5
#: Cases a local worker process runs before it exits, by kind (default one): a lap takes
#: about as long as a process's start and exit.
CASES_PER_PROCESS = {"lap": 8}


def _context(tasks: list[CaseTask]):
    """The fork-server context; its preload takes effect when the server first starts (once
    per process)."""
    kinds = {task.analysis.kind for task in tasks}
    modules = [*PRELOAD, *(m for kind in sorted(kinds) for m in PRELOAD_BY_KIND.get(kind, ()))]
    context = multiprocessing.get_context("forkserver")
    context.set_forkserver_preload(modules)
    return context


def _child(connection, tasks: list[CaseTask]) -> None:
    """Entry of a worker process: its cases in turn, each record sent when done. Ctrl-C
    is the parent's to handle."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    for task in tasks:
        connection.send(evaluate(task))
    connection.close()


@dataclass
class _Running:
    process: object
    connection: object
    tasks: deque  # (task, attempt) not yet recorded; the first is the one running
    started: float  # when the running case started


class InProcess:
    """Every case in this process, one after another, without a time limit.

    For small studies of fast analyses (``fsae-mbs lap --vary``), where a process per
    case costs more than the case, and where the cases share what the analysis caches
    (the lap's tyre tables). A case that raises is still an error record.
    """

    time_limit_s = None

    @property
    def label(self) -> str:
        return "in this process"

    def map(self, tasks: Iterable[CaseTask]) -> Iterator[CaseRecord]:
        """Run the tasks in order; yields each case's record."""
        for task in tasks:
            yield evaluate(task)


class LocalPool:
    """Up to ``workers`` cases at a time, each process on this machine running a few.

    Parameters
    ----------
    workers : int, optional
        Cases run at once; default the number of cores.
    time_limit_s : float, optional
        Wall time after which a case is killed and stored as an error, s.
    retries : int
        Reruns of a case whose process died (killed, crashed) before it is stored as an error.
    cases_per_process : int, optional
        Cases a worker process runs before it exits (each record is sent as its case
        ends); default by the analysis's kind (:data:`CASES_PER_PROCESS`): one for the
        events, several for the lap, whose cases take about as long as a process's start
        and exit and share its cached tyre tables. A process that dies takes only its
        running case with it; its remaining cases go back to the queue.
    """

    def __init__(
        self,
        workers: int | None = None,
        time_limit_s=None,
        retries: int = 1,
        cases_per_process: int | None = None,
    ):
        self.workers = max(1, int(workers or os.cpu_count() or 1))
        self.time_limit_s = time_limit_s
        self.retries = retries
        self.cases_per_process = cases_per_process

    @property
    def label(self) -> str:
        return f"{self.workers} local worker process{'es' if self.workers > 1 else ''}"

    def map(self, tasks: Iterable[CaseTask]) -> Iterator[CaseRecord]:
        """Run the tasks; yields each case's record when it finishes."""
        tasks = list(tasks)
        context = _context(tasks)
        batch = self.cases_per_process or _batch_size(tasks)
        pending = deque((task, 1) for task in tasks)
        running: list[_Running] = []
        try:
            while pending or running:
                while pending and len(running) < self.workers:
                    take = [pending.popleft() for _ in range(min(batch, len(pending)))]
                    running.append(self._start(context, take))
                wait(
                    [r.connection for r in running] + [r.process.sentinel for r in running],
                    timeout=_POLL_S,
                )
                for item in list(running):
                    records, done = self._check(item, pending)
                    yield from records
                    if done:
                        running.remove(item)
        finally:
            for item in running:  # interrupted (Ctrl-C) or abandoned: no orphans
                item.process.kill()
                item.process.join()

    def _start(self, context, tasks: list) -> _Running:
        receiver, sender = context.Pipe(duplex=False)
        cases = [task for task, _ in tasks]
        process = context.Process(target=_child, args=(sender, cases), daemon=True)
        process.start()
        sender.close()
        return _Running(process, receiver, deque(tasks), time.perf_counter())

    def _check(self, item: _Running, pending: deque) -> tuple[list[CaseRecord], bool]:
        """The records the item's process sent since the last look, and whether the
        process is finished (done, died or killed: its unrun cases are requeued)."""
        records = self._receive(item)
        if not item.tasks:
            item.process.join()
            return records, True
        if item.process.is_alive():
            elapsed = time.perf_counter() - item.started
            if self.time_limit_s is None or elapsed <= self.time_limit_s:
                return records, False
            item.process.kill()
            item.process.join()
            task, attempt = item.tasks.popleft()
            reason = f"time limit: killed after {elapsed:.1f} s (limit {self.time_limit_s:g} s)"
            records.append(CaseRecord.failed(task, reason, elapsed, attempt))
        else:
            item.process.join()
            records += self._receive(item)  # sent just before it ended
            if not item.tasks:
                return records, True
            elapsed = time.perf_counter() - item.started
            task, attempt = item.tasks.popleft()
            if attempt <= self.retries:
                pending.appendleft((task, attempt + 1))
            else:
                code = item.process.exitcode
                reason = f"worker process died (exit code {code}) after {attempt} attempts"
                records.append(CaseRecord.failed(task, reason, elapsed, attempt))
        pending.extendleft(reversed(item.tasks))  # not started: back to the queue's head
        item.tasks.clear()
        return records, True

    @staticmethod
    def _receive(item: _Running) -> list[CaseRecord]:
        records = []
        while item.tasks and item.connection.poll():
            try:
                record = item.connection.recv()
            except EOFError:
                break
            _, attempt = item.tasks.popleft()
            record.attempts = attempt
            records.append(record)
            item.started = time.perf_counter()
        return records


def _batch_size(tasks: list[CaseTask]) -> int:
    """Cases per worker process for these tasks (the smallest of their kinds')."""
    return min((CASES_PER_PROCESS.get(t.analysis.kind, 1) for t in tasks), default=1)


class DaskExecutor:
    """The cases on a Dask distributed cluster, through its client.

    Parameters
    ----------
    scheduler : str, optional
        Address of a running scheduler (``"tcp://host:8786"``); None starts a
        ``LocalCluster`` of ``workers`` single-threaded worker processes.
    workers : int, optional
        Worker processes of the local cluster; default the number of cores.
    time_limit_s : float, optional
        A case running longer is cancelled, its worker restarted, and the case stored as
        an error, s.
    retries : int
        Dask reruns a case whose worker died; after ``retries + 1`` deaths it is an error.

    Each worker needs fsae_mbs installed and the vehicle, track and output folders at the
    same paths (a shared file system) on a remote cluster.
    """

    def __init__(
        self,
        scheduler: str | None = None,
        workers: int | None = None,
        time_limit_s=None,
        retries: int = 1,
    ):
        require_extra("distributed", "cluster")
        self.scheduler = scheduler
        self.workers = max(1, int(workers or os.cpu_count() or 1))
        self.time_limit_s = time_limit_s
        self.retries = retries

    @property
    def label(self) -> str:
        if self.scheduler:
            return f"Dask cluster at {self.scheduler}"
        return f"Dask LocalCluster of {self.workers} worker processes"

    def map(self, tasks: Iterable[CaseTask]) -> Iterator[CaseRecord]:
        """Run the tasks on the cluster; yields each case's record when it finishes."""
        import dask  # lazy: dask
        from distributed import Client, LocalCluster  # lazy: distributed

        with dask.config.set({"distributed.scheduler.allowed-failures": self.retries}):
            cluster = None
            if self.scheduler is None:
                cluster = LocalCluster(
                    n_workers=self.workers,
                    threads_per_worker=1,
                    processes=True,
                    dashboard_address=None,
                )
            client = Client(self.scheduler or cluster)
            try:
                yield from self._run(client, deque(tasks))
            finally:
                client.close()
                if cluster is not None:
                    cluster.close()

    def _run(self, client, pending: deque) -> Iterator[CaseRecord]:
        from distributed import wait as dask_wait  # lazy: distributed

        running: dict = {}  # future -> (task, submitted)
        try:
            while pending or running:
                slots = max(1, sum(client.nthreads().values()))
                while pending and len(running) < slots:
                    task = pending.popleft()
                    future = client.submit(evaluate, task, key=f"case-{task.case_id}", pure=False)
                    running[future] = (task, time.perf_counter())
                try:
                    dask_wait(list(running), timeout=_POLL_S, return_when="FIRST_COMPLETED")
                except TimeoutError:
                    pass
                for future in [f for f in running if f.done()]:
                    task, submitted = running.pop(future)
                    yield self._record(future, task, submitted)
                yield from self._enforce_limit(client, running)
        finally:
            client.cancel(list(running))

    def _record(self, future, task: CaseTask, submitted: float) -> CaseRecord:
        try:
            return future.result()
        except Exception as error:  # noqa: BLE001 - a lost worker is data, the study goes on
            elapsed = time.perf_counter() - submitted
            return CaseRecord.failed(
                task, f"{type(error).__name__}: {error}", elapsed, self.retries + 1
            )

    def _enforce_limit(self, client, running: dict) -> Iterator[CaseRecord]:
        if self.time_limit_s is None:
            return
        now = time.perf_counter()
        late = [f for f, (_, submitted) in running.items() if now - submitted > self.time_limit_s]
        if not late:
            return
        processing = client.processing()
        keys = {f.key for f in late}
        stuck = [worker for worker, held in processing.items() if keys & set(held)]
        client.cancel(late)
        if stuck:
            client.restart_workers(stuck)
        for future in late:
            task, submitted = running.pop(future)
            elapsed = now - submitted
            yield CaseRecord.failed(
                task,
                f"time limit: cancelled after {elapsed:.1f} s (limit "
                f"{self.time_limit_s:g} s), worker restarted",
                elapsed,
            )
