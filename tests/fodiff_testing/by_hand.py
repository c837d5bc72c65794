"""A graph started as a user starts it by hand: record.py, then each node's script."""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Callable, Mapping
from pathlib import Path

from fodiff_testing.processes import SCRIPTS, stop

# Wraps a node's command line, e.g. to run it in a network namespace; by node kind.
Wrapper = Callable[[str], list[str]]


def run_graph_by_hand(
    parameters: Path,
    bag: Path,
    *,
    robots: int = 4,
    wrap: Wrapper = lambda kind: [],
    env: Mapping[str, str] | None = None,
    timeout: float = 180.0,
) -> list[int]:
    """Start record.py, the field (waiting for it), the coordinator and the actuators;
    return their exit codes once all have ended (each bounded by ``timeout``).

    ``wrap(kind)`` (kind: recorder, field, coordinator, actuator) prefixes a command line.
    """
    environment = dict(os.environ if env is None else env)

    def start(kind: str, script: str, *args: str) -> subprocess.Popen[bytes]:
        command = [*wrap(kind), sys.executable, str(SCRIPTS / script), *args]
        return subprocess.Popen(command, env=environment)

    params = ["--params", str(parameters)]
    processes = [start("recorder", "record.py", str(bag), "--scenario", str(parameters))]
    try:
        processes += [
            start("field", "run_field.py", *params, "--ros-args", "-p", "lockstep.listeners:=1"),
            start("coordinator", "run_coordinator.py", *params),
            *(
                start("actuator", "run_actuator.py", "--id", str(i), *params)
                for i in range(robots)
            ),
        ]
        return [process.wait(timeout=timeout) for process in processes]
    finally:
        for process in processes:
            stop(process)
