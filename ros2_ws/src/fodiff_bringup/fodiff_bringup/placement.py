"""Which CPU each node process of a multi-process run is bound to, as MPI launchers bind ranks.

The launcher deals the node processes out over the CPUs it may use, round robin in lockstep
order: field, coordinator, then the actuators by id. On two CPUs the field and the even
robots share the first, the coordinator and the odd robots the second, so each step's two
serial phases (the field's, then the coordinator's) fall on different CPUs and the robots
split evenly. Why bind at all: left to the scheduler, every process wakes on whichever CPU
is idle and runs with cold caches there; bound, each CPU serves the same few processes
every step. Measured with the 6 s static run on two shared cores: stepping 10-15% faster,
with less CPU per step (``docs/design-notes.md``).

``FODIFF_PINNING=none`` leaves the placement to the system. Binding needs nothing special
(a process may restrict its children's CPUs); where the system refuses, the run goes on
unbound with a warning.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Mapping, Sequence

from fodiff_core.errors import ParameterError
from fodiff_ros.environment import environment_choice

PINNING_ENV = "FODIFF_PINNING"
ROUND_ROBIN = "round-robin"
NONE = "none"
PINNINGS = (ROUND_ROBIN, NONE)


def pinning_choice(environ: Mapping[str, str]) -> str:
    """The placement ``environ`` asks for (``round-robin`` when unset).

    Raises:
        ParameterError: the variable names no known placement.
    """
    return environment_choice(environ, PINNING_ENV, PINNINGS)


def cpu_plan(nodes: Sequence[str], cpus: Sequence[int]) -> dict[str, int]:
    """The CPU of each node, dealt round robin over ``cpus`` in the order of ``nodes``."""
    if not cpus:
        raise ParameterError("cpu_plan needs at least one CPU")
    ordered = sorted(cpus)
    return {node: ordered[index % len(ordered)] for index, node in enumerate(nodes)}


def node_cpus(nodes: Sequence[str], environ: Mapping[str, str] = os.environ) -> dict[str, int]:
    """The plan for ``nodes`` (lockstep order) over this process's CPUs; empty when unbound.

    Raises:
        ParameterError: ``FODIFF_PINNING`` names no known placement.
    """
    if pinning_choice(environ) == NONE or not hasattr(os, "sched_setaffinity"):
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
