"""A node process runs its threads under Linux's SCHED_BATCH policy: a woken thread waits its turn.

Why: with one process per node on two cores, every lockstep message wakes threads of the
receiving process (Fast DDS' transport thread, then the executor's), and every reliable write
wakes the writer's event thread twice (each sample restarts its heartbeat timer). Under the
default policy each of these wake-ups preempts the thread that is running, usually another
node's step, which then goes on with cold caches: about 25 involuntary context switches a step
(measured, 6 s static run). Under SCHED_BATCH (sched(7)) a woken thread does not preempt; it
runs once the running thread blocks or has used its time slice. The lockstep loses nothing by
that: a node that has sent its messages waits for the next ones and blocks at once.

The launcher of a multi-process run watches the graph from its own process (its monitor
subscribes to field/state), so while it runs the graph its thread and the Fast DDS threads
it starts take SCHED_BATCH as well (``batch_thread``): their wake-ups preempted the nodes'
steps the same way, about 7% of the stepping time once the nodes are bound to CPUs.

``FODIFF_SCHEDULING=default`` keeps the system's policy. Threads under another policy than
the default one (real-time settings from a Fast DDS profile, for instance) are left alone.
"""

from __future__ import annotations

import os
import threading
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path

from fodiff_ros.environment import environment_choice

SCHEDULING_ENV = "FODIFF_SCHEDULING"
BATCH = "batch"
DEFAULT = "default"
POLICIES = (BATCH, DEFAULT)


def scheduling_choice(environ: Mapping[str, str]) -> str:
    """The policy ``environ`` asks for (``batch`` when unset).

    Raises:
        ParameterError: the variable names no known policy.
    """
    return environment_choice(environ, SCHEDULING_ENV, POLICIES)


def _batch_wanted(environ: Mapping[str, str]) -> bool:
    return scheduling_choice(environ) == BATCH and hasattr(os, "SCHED_BATCH")


def _to_batch(thread_id: int) -> bool:
    """Move the thread from the default policy to SCHED_BATCH; False if it has another one."""
    if os.sched_getscheduler(thread_id) != os.SCHED_OTHER:
        return False
    os.sched_setscheduler(thread_id, os.SCHED_BATCH, os.sched_param(0))
    return True


def apply_scheduling(environ: Mapping[str, str] = os.environ) -> int:
    """Put this process's threads, and those they start later, under the chosen policy.

    Threads inherit their creator's policy, so this runs before the ROS context exists.
    Returns how many threads were moved (0 on systems without SCHED_BATCH).

    Raises:
        ParameterError: ``FODIFF_SCHEDULING`` names no known policy.
    """
    if not _batch_wanted(environ):
        return 0
    moved = 0
    for task in Path("/proc/self/task").iterdir():
        try:
            moved += _to_batch(int(task.name))
        except OSError:  # the thread ended meanwhile
            continue
    return moved


@contextmanager
def batch_thread(environ: Mapping[str, str] = os.environ) -> Iterator[bool]:
    """Run the calling thread, and the threads it starts meanwhile, under the chosen policy.

    On exit the calling thread gets its policy back; the threads it started keep theirs
    (they end with the ROS context they serve). Yields whether the thread was moved.

    Raises:
        ParameterError: ``FODIFF_SCHEDULING`` names no known policy.
    """
    thread_id = threading.get_native_id()
    moved = _batch_wanted(environ) and _to_batch(thread_id)
    try:
        yield moved
    finally:
        if moved:
            os.sched_setscheduler(thread_id, os.SCHED_OTHER, os.sched_param(0))
