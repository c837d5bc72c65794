"""Local Dask workers forked from this process while it still runs a single thread.

A forked worker has every module this process imported (numpy, scipy, distributed, the
core) and starts in milliseconds, where a fresh interpreter or a fork server imports them
again: about a second of a sweep on two cores. A process forked while other threads run
can inherit a lock that one of them held and wait on it forever, and Dask's nanny forks
from a thread of its own beside the scheduler's event loop. So each worker's *keeper* is
forked before the scheduler, or any thread, starts: it waits on a pipe for the scheduler's
address and forks the worker from its own single thread, again whenever the worker dies
(as the nanny restarts one), until the worker ends cleanly or this process goes away.
"""

from __future__ import annotations

import asyncio
import importlib
import multiprocessing
import os
import signal
import threading
import time
import types
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from multiprocessing.connection import Connection

import dask
from distributed import LocalCluster, Worker
from distributed.comm import get_address_host
from distributed.utils import silence_logging_cmgr
from distributed.versions import get_versions

CONNECT_TIMEOUT = 30.0
"""Seconds a worker tries to reach its scheduler before it gives up."""
STOP_TIMEOUT = 5.0
"""Seconds the keepers get to end after the scheduler closed, before they are terminated."""
SCHEDULER_OPTIONS: dict[str, object] = {"dashboard_address": "127.0.0.1:0"}
"""A local scheduler without dashboard still serves its HTTP routes (health, metrics), by
default on Dask's dashboard port 8787, which another cluster on this machine may hold: on a
free port of the loopback instead."""


def can_fork() -> bool:
    """Whether this process runs one thread (of Python or of any library), so a fork is safe.

    Linux only (it counts ``/proc/self/task``); elsewhere False.
    """
    try:
        threads = len(os.listdir("/proc/self/task"))
    except OSError:
        return False
    return threads == 1 and threading.active_count() == 1


@contextmanager
def forked_cluster(count: int, *, silence_logs: int) -> Iterator[LocalCluster]:
    """A LocalCluster of ``count`` single-threaded workers forked from this process.

    Call it only when :func:`can_fork`. The keepers are forked first; the scheduler then
    starts (no dashboard, logs below ``silence_logs`` dropped) and each keeper gets its
    address. The cluster is yielded once its workers run, as a LocalCluster that starts
    its own is (:func:`wait_until_running`). On exit the scheduler closes its workers and
    the keepers end; a keeper still running after :data:`STOP_TIMEOUT` is terminated with
    its worker.
    """
    _prepare_workers()
    context = multiprocessing.get_context("fork")
    keepers: list[multiprocessing.process.BaseProcess] = []
    addresses: list[Connection] = []
    try:
        for _ in range(count):
            receive, send = context.Pipe(duplex=False)
            addresses.append(send)
            keeper = context.Process(
                target=_keep, args=(receive, tuple(addresses), os.getpid(), silence_logs),
                name="fodiff-worker-keeper",
            )
            keeper.start()
            receive.close()
            keepers.append(keeper)
        with LocalCluster(
            n_workers=0, processes=True, dashboard_address=None, silence_logs=silence_logs,
            scheduler_kwargs=SCHEDULER_OPTIONS,
        ) as cluster:
            for send in addresses:
                send.send(cluster.scheduler_address)
                send.close()
            wait_until_running(cluster, count)
            yield cluster
    finally:
        for send in addresses:
            send.close()
        _end(keepers)


def wait_until_running(cluster: LocalCluster, count: int) -> None:
    """Return once ``count`` workers run on the cluster's scheduler (in this process).

    Tasks sent before then go to the first worker that runs, which takes two at once
    (Dask's worker saturation, 1.1 tasks per thread, rounded up): a sweep of two points
    had both on one worker and the other idle. ``Client.wait_for_workers`` would ask the
    scheduler every 0.1 s, a tenth of a second of a sweep; this reads the scheduler's set
    of running workers (its length, safe to read from this thread) every 2 ms, for as long
    as a worker tries to reach the scheduler.

    Raises:
        TimeoutError: fewer than ``count`` workers run after :data:`CONNECT_TIMEOUT`.
    """
    deadline = time.monotonic() + CONNECT_TIMEOUT
    while (running := len(cluster.scheduler.running)) < count:
        if time.monotonic() > deadline:
            raise TimeoutError(f"{running} of the local cluster's {count} workers are "
                               f"running after {CONNECT_TIMEOUT:g} s")
        time.sleep(0.002)


def _prepare_workers() -> None:
    """Do here once, before the forks, what each worker would otherwise do as it starts.

    A worker sends its package versions and platform when it registers (the first answer
    reads every package's metadata and runs ``uname -p``), and imports tornado's asyncio
    bridge and the modules of its HTTP routes: about 20 ms of each worker's start, which
    every fork inherits done.
    """
    get_versions()
    importlib.import_module("tornado.platform.asyncio")
    for module in dask.config.get("distributed.worker.http.routes"):
        importlib.import_module(module)


def _end(keepers: Sequence[multiprocessing.process.BaseProcess]) -> None:
    """Wait for the keepers to end; terminate (by PID) those that do not in time."""
    for keeper in keepers:
        keeper.join(STOP_TIMEOUT)
        if keeper.exitcode is None:
            keeper.terminate()
            keeper.join()


def _stop(signum: int, frame: types.FrameType | None) -> None:
    """SIGTERM in a keeper: leave its loop, which terminates the worker."""
    raise SystemExit(128 + signum)


def _keep(
    receive: Connection, senders: tuple[Connection, ...], parent: int, silence_logs: int
) -> None:
    """A keeper process: fork the worker once the address comes, again if it dies."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is for the sweep's process
    signal.signal(signal.SIGTERM, _stop)
    for send in senders:  # this keeper's and the earlier ones' write ends: EOF must reach
        send.close()
    try:
        address = receive.recv()
    except EOFError:  # the sweep ended before its scheduler started
        return
    receive.close()
    context = multiprocessing.get_context("fork")
    while os.getppid() == parent:
        worker = context.Process(target=_serve, args=(address, silence_logs),
                                 name="fodiff-worker")
        worker.start()
        try:
            worker.join()
        finally:
            if worker.exitcode is None:
                worker.terminate()
                worker.join()
        if worker.exitcode == 0:  # closed by its scheduler, or the scheduler went away
            return


def _serve(address: str, silence_logs: int) -> None:
    """A worker process: one single-threaded Dask worker of the scheduler at ``address``."""
    signal.signal(signal.SIGTERM, signal.SIG_DFL)

    async def serve() -> None:
        # No memory limit: a point's document is small, so there is nothing to spill or pause
        # for, and no monitor to run. The worker listens on its scheduler's host (the
        # loopback), as a LocalCluster's own do: a worker runs any function it is sent, and
        # Worker's default host is every interface.
        async with Worker(address, host=get_address_host(address), nthreads=1,
                          memory_limit=0, death_timeout=CONNECT_TIMEOUT) as worker:
            await worker.finished()

    with silence_logging_cmgr(silence_logs):  # from its start to its end, the close included
        asyncio.run(serve())
