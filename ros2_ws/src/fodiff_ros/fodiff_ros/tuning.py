"""Process tuning of one process per node: SCHED_BATCH, one CPU each, fodiff's Fast DDS profile.

With every node in its own process, each lockstep message wakes threads that preempt another
node's step and leave it with cold caches; these settings keep the running step running (see
docs/architecture.md, "Process tuning", and docs/design-notes.md for why each one helps).
The FODIFF_* environment variables are read once, into a :class:`Tuning`, by whoever starts
the processes (``fodiff_ros.runner.run_node``, ``fodiff_bringup.launch.run_processes``,
``run_system``); any value they do not know raises :class:`~fodiff_ros.errors.TuningError`.
"""

from __future__ import annotations

import os
import sys
import threading
from collections.abc import Iterator, Mapping, MutableMapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

from fodiff_ros.errors import TuningError

SCHEDULING_ENV = "FODIFF_SCHEDULING"
BATCH = "batch"
DEFAULT = "default"
POLICIES = (BATCH, DEFAULT)

PINNING_ENV = "FODIFF_PINNING"
ROUND_ROBIN = "round-robin"
NONE = "none"
PINNINGS = (ROUND_ROBIN, NONE)

PROFILES_ENV = "FASTDDS_DEFAULT_PROFILES_FILE"
WORKING_DIRECTORY_PROFILE = "DEFAULT_FASTDDS_PROFILES.xml"
PROFILE = Path(__file__).with_name("fastdds_profile.xml")


def _choice(environ: Mapping[str, str], variable: str, choices: Sequence[str]) -> str:
    choice = environ.get(variable, choices[0])
    if choice not in choices:
        raise TuningError(f"{variable} = {choice!r}: allowed values are {', '.join(choices)}")
    return choice


@dataclass(frozen=True)
class Tuning:
    """The process settings the FODIFF_* variables choose.

    Attributes:
        scheduling: ``batch`` (threads under SCHED_BATCH) or ``default`` (the system's policy).
        pinning: ``round-robin`` (each node process bound to one CPU) or ``none``.
    """

    scheduling: str = BATCH
    pinning: str = ROUND_ROBIN

    @classmethod
    def from_environment(cls, environ: Mapping[str, str] = os.environ) -> Tuning:
        """Read ``FODIFF_SCHEDULING`` and ``FODIFF_PINNING`` (unset: the defaults).

        Raises:
            TuningError: a variable holds another value (the message names the allowed ones).
        """
        return cls(
            scheduling=_choice(environ, SCHEDULING_ENV, POLICIES),
            pinning=_choice(environ, PINNING_ENV, PINNINGS),
        )

    @property
    def batch(self) -> bool:
        """Whether threads go under SCHED_BATCH (asked for, and the system has it)."""
        return self.scheduling == BATCH and hasattr(os, "SCHED_BATCH")


# --- scheduling: a woken thread waits for the running one (sched(7), SCHED_BATCH) ----------


def _to_batch(thread_id: int) -> bool:
    """Move the thread from the default policy to SCHED_BATCH; False if it has another one."""
    if os.sched_getscheduler(thread_id) != os.SCHED_OTHER:
        return False
    os.sched_setscheduler(thread_id, os.SCHED_BATCH, os.sched_param(0))
    return True


def apply_scheduling(tuning: Tuning) -> int:
    """Put this process's threads, and those they start later, under ``tuning``'s policy.

    Threads inherit their creator's policy, so this runs before the ROS context exists.
    Threads under another policy than the default one are left alone. Returns how many
    threads were moved (0 on systems without SCHED_BATCH).
    """
    if not tuning.batch:
        return 0
    moved = 0
    for task in Path("/proc/self/task").iterdir():
        try:
            moved += _to_batch(int(task.name))
        except OSError:  # the thread ended meanwhile
            continue
    return moved


@contextmanager
def batch_thread(tuning: Tuning) -> Iterator[bool]:
    """Run the calling thread, and the threads it starts meanwhile, under ``tuning``'s policy.

    The launcher's thread watches the graph while it runs, and its wake-ups preempt the nodes
    as theirs would. On exit the calling thread gets its policy back; the threads it started
    keep theirs (they end with the ROS context they serve). Yields whether it was moved.
    """
    thread_id = threading.get_native_id()
    moved = tuning.batch and _to_batch(thread_id)
    try:
        yield moved
    finally:
        if moved:
            os.sched_setscheduler(thread_id, os.SCHED_OTHER, os.sched_param(0))


# --- placement: each node process on one CPU, round robin in lockstep order -----------------


def cpu_plan(nodes: Sequence[str], cpus: Sequence[int]) -> dict[str, int]:
    """The CPU of each node, dealt round robin over ``cpus`` in the order of ``nodes``.

    In lockstep order (field, coordinator, actuators by id) on two CPUs, the field and the
    even robots share the first, the coordinator and the odd robots the second: the step's two
    serial phases fall on different CPUs, as MPI launchers bind their ranks.

    Raises:
        TuningError: no CPU to deal out.
    """
    if not cpus:
        raise TuningError("cpu_plan needs at least one CPU")
    ordered = sorted(cpus)
    return {node: ordered[index % len(ordered)] for index, node in enumerate(nodes)}


def node_cpus(nodes: Sequence[str], tuning: Tuning) -> dict[str, int]:
    """The plan for ``nodes`` (lockstep order) over this process's CPUs; empty when unbound."""
    if tuning.pinning == NONE or not hasattr(os, "sched_setaffinity"):
        return {}
    return cpu_plan(nodes, sorted(os.sched_getaffinity(0)))


def bind(pid: int, cpu: int) -> bool:
    """Bind the process ``pid`` (its threads to come inherit it) to ``cpu``; False if refused."""
    try:
        os.sched_setaffinity(pid, {cpu})
    except OSError as err:
        print(f"warning: process {pid} not bound to CPU {cpu}: {err}", file=sys.stderr)
        return False
    return True


# --- Fast DDS: fodiff's profile, unless the user has one -----------------------------------


def use_fodiff_profile(environ: MutableMapping[str, str] = os.environ) -> bool:
    """Name ``fastdds_profile.xml`` in ``environ`` unless the user named one; True if it did.

    Fast DDS reads the file ``FASTDDS_DEFAULT_PROFILES_FILE`` names (else
    ``DEFAULT_FASTDDS_PROFILES.xml`` in the working directory) when the process creates its
    first participant, so call this before the first ROS context. The profile says what
    fodiff's writers change and why.
    """
    if PROFILES_ENV in environ or Path(WORKING_DIRECTORY_PROFILE).is_file():
        return False
    environ[PROFILES_ENV] = str(PROFILE)
    return True
