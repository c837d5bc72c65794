"""The sweep engine: the points not yet stored, run on a Dask cluster, stored as they finish.

By default a :class:`distributed.LocalCluster` is started for the sweep, one single-threaded
worker process per CPU this process may use; with a scheduler address the same sweep runs
on an existing cluster (``dask scheduler`` and ``dask worker`` processes, each with fodiff
importable). A failed point is reported with its parameters and the others go on.
"""

from __future__ import annotations

import logging
import os
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import TextIO

import dask
from distributed import Client, LocalCluster, as_completed
from distributed.utils import get_mp_context
from tqdm import tqdm

from fodiff_experiments.forked import SCHEDULER_OPTIONS, can_fork, forked_cluster
from fodiff_experiments.points import Point
from fodiff_experiments.runner import run_point
from fodiff_experiments.store import SweepStore

CONNECT_TIMEOUT = 30.0
"""Seconds to wait for an existing scheduler to answer."""
PRELOAD = ("distributed", "fodiff_experiments.runner", "fodiff_experiments.tuning")
"""Modules the local workers' fork server (used when forking is unsafe) imports once."""
LOCAL_CONFIG: dict[str, object] = {
    "distributed.worker.multiprocessing-method": "forkserver",
    # The statistical profiler walks the running task's stack every 10 ms in each worker:
    # about 10% of a worker's CPU during a sweep, for a dashboard the local cluster lacks.
    "distributed.worker.profile.enabled": False,
    # Event-loop ticks (20 ms), memory checks (100 ms) and system statistics (500 ms) in
    # every worker and in the scheduler/nanny process: 2-3% of a core each, idle or not.
    "distributed.admin.tick.interval": "1s",
    "distributed.worker.memory.monitor-interval": "1s",
    "distributed.admin.system-monitor.interval": "5s",
    # A fork server's worker gets one BLAS thread, as scripts/env.sh gives the command and
    # so a forked worker, and no MALLOC_TRIM_THRESHOLD_ (Dask's 65536 makes glibc map and
    # unmap every array above 128 KB, the field's 392 KB SOE state among them: 7 times the
    # page faults of a plain process, about 3% of a point's CPU).
    "distributed.nanny.pre-spawn-environ": {
        "OMP_NUM_THREADS": 1, "MKL_NUM_THREADS": 1, "OPENBLAS_NUM_THREADS": 1,
    },
}
"""Dask settings of the local cluster: its workers spend their CPU on the points."""


def default_workers() -> int:
    """One worker per CPU this process may run on."""
    return len(os.sched_getaffinity(0))


@contextmanager
def open_client(workers: int | None = None, scheduler: str | None = None) -> Iterator[Client]:
    """A Dask client: on the cluster at ``scheduler``, or on a LocalCluster of ``workers``.

    The LocalCluster (default :func:`default_workers` processes, one thread each, no
    dashboard) lives as long as the context; the client is yielded once every worker
    runs. When this process runs a single thread (a command such as ``sweep.py``), its
    workers are forked from it before the scheduler starts
    (:mod:`fodiff_experiments.forked`): they have its modules and start in milliseconds.
    Otherwise (a test, a notebook: threads running) Dask's nanny starts them from a fork
    server that has imported distributed and the experiments' modules once
    (:data:`PRELOAD`), about a second; forking a process that runs threads is not safe.
    Either way Dask's background work that serves only a dashboard is off or slowed
    (:data:`LOCAL_CONFIG`).
    """
    if scheduler is not None:
        with Client(scheduler, timeout=CONNECT_TIMEOUT) as client:
            yield client
        return
    count = default_workers() if workers is None else workers
    with dask.config.set(LOCAL_CONFIG), local_cluster(count) as cluster, Client(cluster) as client:
        yield client


@contextmanager
def local_cluster(count: int) -> Iterator[LocalCluster]:
    """The LocalCluster of :func:`open_client`: forked workers if safe, else the fork server."""
    if can_fork():
        with forked_cluster(count, silence_logs=logging.ERROR) as cluster:
            yield cluster
        return
    # distributed names its own preload on first use; ours replaces it before the server
    # starts (later calls change nothing: the server runs once per process).
    get_mp_context().set_forkserver_preload(list(PRELOAD))
    with LocalCluster(
        n_workers=count,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
        silence_logs=logging.ERROR,
        scheduler_kwargs=SCHEDULER_OPTIONS,
    ) as cluster:
        yield cluster


@dataclass
class SweepOutcome:
    """What a run of a sweep did: points run now, found done, and failed (with the reason)."""

    ran: list[Point] = field(default_factory=list)
    skipped: list[Point] = field(default_factory=list)
    failures: list[tuple[Point, str]] = field(default_factory=list)


def run_sweep(
    points: Sequence[Point],
    store: SweepStore,
    client: Client,
    *,
    stream: TextIO | None = None,
) -> SweepOutcome:
    """Run the points of ``points`` not in ``store`` on ``client``; store each as it ends.

    Args:
        points: The sweep's points.
        store: Where results are (and go).
        client: The Dask client to run on.
        stream: Where the progress bar and the failures are written (None: silent).
    """
    outcome = SweepOutcome(skipped=[point for point in points if store.done(point)])
    todo = [point for point in points if not store.done(point)]
    futures = client.map(run_point, todo, key=[f"fodiff-point-{p.key}" for p in todo])
    pending = {future.key: point for future, point in zip(futures, todo, strict=True)}
    with tqdm(
        total=len(points),
        initial=len(outcome.skipped),
        unit="point",
        file=stream,
        disable=stream is None,
        dynamic_ncols=True,
    ) as bar:
        # Each result is fetched by the client's event loop as its task ends, not asked for
        # from this thread afterwards.
        for future, result in as_completed(futures, with_results=True, raise_errors=False):
            point = pending.pop(future.key)
            if future.status == "error":
                error = future.exception()
                reason = f"{type(error).__name__}: {error}"
                outcome.failures.append((point, reason))
                bar.write(f"sweep: point {point.label()} failed: {reason}", file=stream)
            else:
                store.write(result)
                outcome.ran.append(point)
            future.release()
            bar.update()
    return outcome
