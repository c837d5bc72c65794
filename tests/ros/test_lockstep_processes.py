"""Every node in its own process, started through the entry scripts: still bit-identical."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import pytest
from fodiff_bringup.launch import run_processes
from fodiff_testing.processes import process_table
from fodiff_testing.runs import assert_identical, headless, short

pytestmark = [pytest.mark.ros, pytest.mark.slow]

ACTUATORS = [f"actuator_{i}" for i in range(4)]


def node_thread_policies() -> dict[str, set[int]]:
    """The scheduling policies of the threads of this process's node processes, by script."""
    policies: dict[str, set[int]] = {}
    for pid, fields in process_table():
        if int(fields[1]) != os.getpid():
            continue
        try:
            command = Path(f"/proc/{pid}/cmdline").read_bytes().split(b"\0")
        except OSError:
            continue  # ended meanwhile
        scripts = [Path(part.decode()).name for part in command if part.endswith(b".py")]
        if not scripts or not scripts[0].startswith("run_"):
            continue
        for task in Path(f"/proc/{pid}/task").iterdir():
            try:
                policies.setdefault(scripts[0], set()).add(os.sched_getscheduler(int(task.name)))
            except OSError:
                continue
    return policies


def test_processes_started_field_first_equal_headless_driver() -> None:
    seen: dict[str, set[int]] = {}

    def look_at_the_nodes(_: Any) -> None:
        if not seen:
            seen.update(node_thread_policies())

    outcome = run_processes(
        short("static"),
        order=["field", "coordinator", *ACTUATORS],
        start_delay=0.3,
        wall_timeout=180.0,
        progress=look_at_the_nodes,
    )
    assert outcome.failures == []
    assert outcome.complete
    assert_identical(outcome.result, headless("static"))
    if hasattr(os, "SCHED_BATCH"):  # every thread of every node, Fast DDS' too
        assert seen == {
            script: {os.SCHED_BATCH}
            for script in ("run_field.py", "run_coordinator.py", "run_actuator.py")
        }


def test_processes_started_actuators_first_equal_headless_driver() -> None:
    outcome = run_processes(
        short("moving"),
        order=[*ACTUATORS, "coordinator", "field"],
        start_delay=0.3,
        wall_timeout=180.0,
    )
    assert outcome.failures == []
    assert outcome.complete
    assert_identical(outcome.result, headless("moving"))
