"""Run a study's variants in batches: serially, on a local Dask cluster, or on a scheduler.

Variants are cut into batches of consecutive indices (one Dask task each, so scheduling costs
little against the solves; :func:`default_batch_size`); each finished batch comes back as its
encoded Parquet part and is added to the dataset as it arrives. A rerun skips the variants
already present, so an interrupted study finishes with exactly the rows of an uninterrupted
one: each variant's values and seed depend only on the study and its index, never on the
worker, the batch or the order.

Faults: a worker lost mid-run (killed, its machine gone) costs only its batches, which Dask
runs again elsewhere (counted from the scheduler's ``remove-worker`` events, reported as
``StudyRun.retried``); a client killed mid-run leaves whole parts only, and the rerun computes
the rest; a second run on the same directory is refused while the first holds its lock
(:mod:`hypoid_mbs.studies.lock`); an output directory that stops accepting writes ends the
run with an :class:`~hypoid_mbs.errors.OutputError` saying how many rows are saved, and a
later run resumes from them.

Scheduler: ``"serial"`` (this process), ``None`` (a ``LocalCluster`` of one single-threaded
worker process per core; the address in ``DASK_SCHEDULER_ADDRESS`` if set), or an address
``tcp://HOST:PORT`` of a running cluster whose workers have hypoid_mbs installed.
"""

from __future__ import annotations

import itertools
import os
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hypoid_mbs.errors import HypoidInputError, OutputError
from hypoid_mbs.studies import dataset
from hypoid_mbs.studies.lock import study_lock
from hypoid_mbs.studies.sampling import design_values, variant_seed
from hypoid_mbs.studies.study_file import Study
from hypoid_mbs.studies.variants import OK, evaluate_batch

# Variants per task, per stacked solve and per Parquet part, by default (default_batch_size):
# a study's size / BATCHES_PER_STUDY, within [MIN_BATCH, MAX_BATCH]. Measured on the seed study
# (1000 speeds; hypoid-mbs scheduler and 2 workers on 2 cores): the client and the scheduler
# each spend ~5 ms of CPU per task whatever its size, 71 and 90 us per variant in batches of
# 64, 22 and 29 us in batches of 256, CPU taken from the workers when they have all the
# cores. Stacks of 64 to 256 solve at the same CPU per variant (32: 15 % more); a stack of 256
# peaks at ~230 MiB in its worker (64: ~200 MiB).
MIN_BATCH = 64
MAX_BATCH = 256
BATCHES_PER_STUDY = 16  # at least this many tasks (where MIN_BATCH allows): work for every
# worker of a small cluster until the end of the study
SCHEDULER_ENV = "DASK_SCHEDULER_ADDRESS"
CONNECT_TIMEOUT_S = 10
# Batches in flight per worker thread (at least MIN_IN_FLIGHT): enough that no worker waits
# for its next task, few enough that memory does not grow with the study.
IN_FLIGHT_PER_THREAD = 4
MIN_IN_FLIGHT = 8


@dataclass(frozen=True)
class Progress:
    done: int  # variants finished (this run and earlier runs)
    total: int
    rate: float  # variants per second in this run
    eta_s: float


@dataclass(frozen=True)
class StudyRun:
    path: Path  # the dataset directory
    total: int
    skipped: int  # already present from an earlier run
    computed: int
    failed: int  # rows of this run with a status other than ok
    wall_s: float
    note: str | None
    retried: int | None = None  # batches run again after a worker was lost (None: serial)


def run_batch(study: Study, indices: list[int], values: np.ndarray) -> list[dict]:
    """Evaluate consecutive variants, solved together where possible."""
    return evaluate_batch(study, indices, values, [variant_seed(study, i) for i in indices])


@dataclass(frozen=True)
class BatchPart:
    """A finished batch as the task returns it: its Parquet part, encoded in the worker, with
    what the client needs to file and count it without decoding it."""
    first: int  # the lowest variant index: the part's file name
    rows: int
    failed: int  # rows with a status other than ok
    parquet: bytes


def run_batch_part(study: Study, indices, values: np.ndarray) -> BatchPart:
    """One Dask task: :func:`run_batch` as its encoded Parquet part (built in the worker, so
    the client only writes bytes: the client shares the cores with the workers). ``indices``
    a list or an integer array (as submitted: Dask walks a list's every item)."""
    indices = [int(i) for i in indices]
    rows = run_batch(study, indices, values)
    return BatchPart(min(indices), len(rows), sum(r["status"] != OK for r in rows),
                     dataset.encode_part(dataset.rows_table(study, rows)))


def default_batch_size(total: int) -> int:
    """Variants per batch for a study of ``total`` variants: total / BATCHES_PER_STUDY within
    [MIN_BATCH, MAX_BATCH]. A function of the study alone, not of the cluster, so a rerun
    anywhere cuts the same batches (every variant in the company it had)."""
    return min(MAX_BATCH, max(MIN_BATCH, -(-total // BATCHES_PER_STUDY)))


def _batches(total: int, done: set[int], size: int) -> list[list[int]]:
    """Fixed ranges [k size, (k + 1) size) less the variants present. A batch is written as
    one part, so with an unchanged batch size a rerun solves exactly the batches of the
    first run: every variant in the company it had (bit-identical rows)."""
    out = []
    for lo in range(0, total, size):
        todo = [i for i in range(lo, min(lo + size, total)) if i not in done]
        if todo:
            out.append(todo)
    return out


def _client(scheduler: str | None, workers: int | None):
    from dask.distributed import Client, LocalCluster

    address = scheduler or os.environ.get(SCHEDULER_ENV)
    if address:
        try:
            return Client(address, timeout=CONNECT_TIMEOUT_S), None
        except (OSError, TimeoutError, ValueError) as exc:
            field = "--scheduler" if scheduler else SCHEDULER_ENV
            raise HypoidInputError(field, address, "the address of a running Dask scheduler, "
                                   f"tcp://HOST:PORT ({type(exc).__name__}: {exc})") from None
    n = workers or os.cpu_count() or 1
    with worker_environment():
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                               host="127.0.0.1", dashboard_address=None)
    return Client(cluster), cluster


# Dask's clocked housekeeping, slowed for study processes. Measured idle on 2 cores (a
# scheduler, 2 nannies and their 2 workers): 118 ms of CPU per second with Dask's defaults
# (49 ms/s with only the event-loop health tick, every 20 ms in each process, slowed), 24 ms/s
# with these: CPU the workers get back when they have all the cores. The tick only feeds the
# "event loop unresponsive" warning (after 3 s); the system monitor a dashboard's plots; the
# memory monitor checks the pause/terminate thresholds, which a study's bounded batches stay
# far from.
HOUSEKEEPING = {
    "distributed.admin.tick.interval": "200ms",  # Dask: 20ms
    "distributed.admin.system-monitor.interval": "5s",  # Dask: 500ms
    "distributed.worker.memory.monitor-interval": "1s",  # Dask: 100ms
}


def worker_environment():
    """Dask config for a local cluster's workers: the nannies' default environment less
    MALLOC_TRIM_THRESHOLD_ (65536 by default). Setting it fixes glibc's mmap threshold, so
    every array of more than 128 KiB is mapped and unmapped afresh: the stacked solver then
    runs 1.8x slower per CPU second (measured: 630 against 1115 variants/s). The BLAS thread
    counts of 1 are kept. The workers' statistical profiler (a stack sample every 10 ms, for
    a dashboard the local cluster does not serve) is off, and the housekeeping that runs on
    a clock whatever the load is slowed (:data:`HOUSEKEEPING`)."""
    import dask
    import distributed  # noqa: F401  (its config defaults are registered on import)

    env = dask.config.get("distributed.nanny.pre-spawn-environ", {})
    return dask.config.set({"distributed.nanny.pre-spawn-environ": {
        k: v for k, v in env.items() if k != "MALLOC_TRIM_THRESHOLD_"},
        "distributed.worker.profile.enabled": False, **HOUSEKEEPING})


def _retried(client, keys: set) -> int:
    """How many of the tasks ``keys`` the scheduler had to run again: those a lost worker was
    processing or held the finished result of, from its ``remove-worker`` events (keys are
    unique per run: ``pure=False``). Counted on the scheduler, which returns one number: its
    event log also holds objects that cannot be sent (a WorkerState), which breaks
    ``Client.get_events``."""
    def count(dask_scheduler, keys):  # pickled by value: the scheduler needs no hypoid_mbs
        lost = set()
        for _, event in dask_scheduler.get_events("all"):
            if isinstance(event, dict) and event.get("action") == "remove-worker":
                lost |= (set(event.get("processing-tasks", ())) |
                         set(event.get("lost-computed-tasks", ()))) & keys
        return len(lost)

    try:
        return client.run_on_scheduler(count, keys=keys)
    except Exception:  # noqa: BLE001 - a scheduler that refuses run_on_scheduler: unknown
        return 0


def run_study(study: Study, logs: str | Path, *, scheduler: str | None = None,
              workers: int | None = None, batch_size: int | None = None,
              on_batch: Callable[[Progress], None] | None = None) -> StudyRun:
    """Run (or resume) ``study``; results under ``logs/<study>/results.parquet``. Refused
    while another run holds the study's directory; an unwritable directory is an
    OutputError after the rows already saved. ``batch_size`` None: :func:`default_batch_size`
    of the study's variants."""
    start = time.perf_counter()
    logs = Path(logs)
    with study_lock(logs / study.name, study.name, study.source) as lock:
        return _run_locked(study, logs, lock, start, scheduler, workers, batch_size, on_batch)


def _run_locked(study, logs, lock, start, scheduler, workers, batch_size, on_batch) -> StudyRun:
    values = design_values(study)
    path, done, note = dataset.prepare(study, logs)
    total = values.shape[0]
    batches = _batches(total, done, batch_size or default_batch_size(total))
    computed = failed = 0
    retried = None

    def arrived(part: BatchPart) -> None:
        nonlocal computed, failed
        try:
            dataset.write_part(path, part.first, part.parquet)
        except OSError as exc:
            saved = len(done) + computed
            raise OutputError(
                f"the study's results directory {path} cannot be written "
                f"({exc.strerror or exc}): {saved} of {total} rows are saved there; run the "
                "study again when it is writable to compute the other "
                f"{total - saved}") from None
        computed += part.rows
        failed += part.failed
        if on_batch is not None:
            wall = time.perf_counter() - start
            rate = computed / wall if wall > 0 else 0.0
            remaining = total - len(done) - computed
            on_batch(Progress(len(done) + computed, total, rate,
                              remaining / rate if rate > 0 else float("inf")))

    if scheduler == "serial":
        for b in batches:
            arrived(run_batch_part(study, b, values[b]))
    elif batches:
        from dask.distributed import as_completed

        try:
            client, cluster = _client(scheduler, workers)
        except HypoidInputError:
            # leave nothing behind for a study that never ran (the lock is still held)
            lock.unlink(missing_ok=True)
            dataset.remove_if_empty(path)
            raise
        try:
            # a fresh key per run: a content-hashed key of an interrupted run may still be
            # being released by the scheduler when the rerun scatters the same study
            remote_study = client.scatter(study, broadcast=True, hash=False)
            pending = iter(batches)
            keys: set = set()
            flight: set = set()

            def submit(b: list[int]):
                fut = client.submit(run_batch_part, remote_study, np.asarray(b), values[b],
                                    pure=False)
                keys.add(fut.key)
                flight.add(fut)
                return fut

            # A window of batches in flight, refilled as each arrives: the client, the
            # scheduler and the workers hold a bounded number of tasks and results whatever
            # the study's size (a 100 000-variant study streams to Parquet in flat memory).
            window = max(IN_FLIGHT_PER_THREAD * sum(client.nthreads().values()), MIN_IN_FLIGHT)
            running = as_completed([submit(b) for b in itertools.islice(pending, window)])
            try:
                for fut in running:
                    part = fut.result()
                    flight.discard(fut)
                    fut.release()  # its result leaves the cluster's memory now
                    arrived(part)
                    nxt = next(pending, None)
                    if nxt is not None:
                        running.add(submit(nxt))
                retried = _retried(client, keys)
            finally:
                client.cancel(list(flight))
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    return StudyRun(path, total, len(done), computed, failed, time.perf_counter() - start,
                    note, retried)
