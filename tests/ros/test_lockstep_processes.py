"""Every node in its own process, started as the launcher starts them: still bit-identical."""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

import pytest
from fodiff_bringup.launch import run_processes
from fodiff_ros.graph import actuator_node, node_names
from fodiff_ros.tuning import cpu_plan
from fodiff_testing.processes import NODE_PROCESSES, process_table
from fodiff_testing.runs import assert_identical, headless, short

pytestmark = [pytest.mark.ros, pytest.mark.slow, NODE_PROCESSES]

ACTUATORS = [actuator_node(i) for i in range(4)]
NODES = node_names(range(4))  # lockstep order
T = TypeVar("T")


def node_threads(read: Callable[[int], T]) -> dict[str, set[T]]:
    """``read(thread id)`` of every thread of this process's node processes, by node name."""
    facts: dict[str, set[T]] = {}
    for pid, fields in process_table():
        if int(fields[1]) != os.getpid():
            continue
        try:
            raw = Path(f"/proc/{pid}/cmdline").read_bytes()
            command = [part.decode() for part in raw.split(b"\0")]
        except OSError:
            continue  # ended meanwhile
        if "-m" not in command:  # the launcher starts python -m fodiff_<node>.<node>_node
            continue
        name = command[command.index("-m") + 1].rpartition(".")[2].removesuffix("_node")
        if name == "actuator":
            name = actuator_node(int(command[command.index("--id") + 1]))
        for task in Path(f"/proc/{pid}/task").iterdir():
            try:
                facts.setdefault(name, set()).add(read(int(task.name)))
            except OSError:
                continue
    return facts


def test_processes_started_field_first_equal_headless_driver() -> None:
    policies: dict[str, set[int]] = {}
    cpus: dict[str, set[frozenset[int]]] = {}
    launcher: list[int] = []  # this thread's policy while it runs the graph

    def look_at_the_nodes(_: Any) -> None:
        if not policies:
            policies.update(node_threads(os.sched_getscheduler))
            cpus.update(node_threads(lambda thread: frozenset(os.sched_getaffinity(thread))))
            launcher.append(os.sched_getscheduler(0))

    outcome = run_processes(
        short("static"),
        order=NODES,
        start_delay=0.3,
        wall_timeout=180.0,
        progress=look_at_the_nodes,
    )
    assert outcome.failures == []
    assert outcome.complete
    assert_identical(outcome.result, headless("static"))
    if hasattr(os, "SCHED_BATCH"):  # every thread of every node, Fast DDS' too
        assert policies == {name: {os.SCHED_BATCH} for name in NODES}
        # the launcher's thread too while the graph runs, and its own policy again after
        assert (launcher, os.sched_getscheduler(0)) == ([os.SCHED_BATCH], os.SCHED_OTHER)
    # every thread of every node on the node's CPU (for 2 CPUs: field and even robots on
    # the first, coordinator and odd robots on the second)
    plan = cpu_plan(NODES, sorted(os.sched_getaffinity(0)))
    assert cpus == {name: {frozenset({plan[name]})} for name in NODES}


def test_processes_started_actuators_first_equal_headless_driver() -> None:
    outcome = run_processes(
        short("moving"),
        order=NODES[::-1],
        start_delay=0.3,
        wall_timeout=180.0,
    )
    assert outcome.failures == []
    assert outcome.complete
    assert_identical(outcome.result, headless("moving"))
