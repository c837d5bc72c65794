"""A robot killed for real is lost, its restart rejoins, and the driver agrees bit for bit."""

from __future__ import annotations

import dataclasses
import os
import signal
import subprocess
from pathlib import Path

import numpy as np
import pytest
from fodiff_bringup.launch import child_environment, node_commands, run_processes
from fodiff_core import driver
from fodiff_core.scenario import Scenario, preset, scenario_yaml
from fodiff_core.system import FieldSnapshot
from fodiff_ros.events import EventKind, robot_changes
from fodiff_ros.graph import COORDINATOR_NODE, FIELD_NODE, actuator_node
from fodiff_testing.processes import process_table, stop
from fodiff_testing.runs import assert_identical

pytestmark = [pytest.mark.ros, pytest.mark.slow]

TIMEOUT = 2.0  # lockstep.timeout: the stall a loss costs is 2 T of wall time
KILLED = 2
KILL_STEP = 300  # t = 1.5 s, control on since t = 1.0 s


def scenario(duration: float) -> Scenario:
    static = preset("static")
    return dataclasses.replace(static, run=dataclasses.replace(static.run, duration=duration))


def actuator_pid(robot_id: int) -> int | None:
    """The PID of the actuator process of ``robot_id`` this process started."""
    for pid, fields in process_table():
        if int(fields[1]) != os.getpid():
            continue
        try:
            command = Path(f"/proc/{pid}/cmdline").read_bytes().split(b"\0")
        except OSError:
            continue
        if b"--id" in command and command[command.index(b"--id") + 1] == str(robot_id).encode():
            return pid
    return None


def test_killed_actuator_is_lost_its_restart_rejoins_and_the_driver_agrees(
    tmp_path: Path,
) -> None:
    run = scenario(8.0)
    parameters = tmp_path / "scenario.yaml"
    parameters.write_text(scenario_yaml(run), encoding="utf-8")
    restart = node_commands(
        parameters, [KILLED], ["-p", f"lockstep.timeout:={TIMEOUT}"]
    )[actuator_node(KILLED)]
    restarted: list[subprocess.Popen[bytes]] = []

    def kill_and_restart(snapshot: FieldSnapshot) -> None:
        if snapshot.step >= KILL_STEP and not restarted:
            pid = actuator_pid(KILLED)
            assert pid is not None
            os.kill(pid, signal.SIGKILL)
            restarted.append(subprocess.Popen(restart, env=child_environment()))

    try:
        outcome = run_processes(
            run,
            ros_arguments=["-p", f"lockstep.timeout:={TIMEOUT}"],
            field_arguments=["-p", "realtime_factor:=1.0"],
            progress=kill_and_restart,
            wall_timeout=240.0,
        )
        assert restarted[0].wait(timeout=30.0) == 0  # the rejoined robot ran to the end
    finally:
        for process in restarted:
            stop(process)
    assert outcome.complete, outcome.failures
    assert outcome.failures == []
    assert outcome.exit_code == 0
    assert outcome.robot_exits == [f"{actuator_node(KILLED)} ended early (killed by SIGKILL)"]
    changes = robot_changes(outcome.events)
    assert [(event.kind, event.robot_id) for event in changes] == [
        (EventKind.LOST, KILLED),
        (EventKind.REJOINED, KILLED),
    ]
    lost, rejoined = changes[0].step, changes[1].step
    # the coordinator saw the loss at the same step, or one later (the robot died after
    # sending its state: it had a cell, but sent no spray), and the rejoin at the same step
    seen = {
        (event.kind, event.node): event.step for event in outcome.events
        if event.robot_id == KILLED
    }
    lost_states = seen[EventKind.LOST, COORDINATOR_NODE]
    assert lost_states in (lost, lost + 1)
    assert seen[EventKind.REJOINED, COORDINATOR_NODE] == rejoined
    assert seen[EventKind.LOST, FIELD_NODE] == lost
    assert KILL_STEP <= lost < rejoined < run.n_steps
    assert rejoined % run.cvt_steps == 0  # at a coverage step
    reference = driver.run(
        run, lost={KILLED: lost}, rejoined={KILLED: rejoined}, lost_states={KILLED: lost_states}
    )
    assert_identical(outcome.result, reference)
    # missing in between, back from its start position afterwards, with fresh memory
    assert np.isnan(outcome.result.positions[lost:rejoined, KILLED]).all()
    start = np.array(run.robots.positions()[KILLED])
    assert np.array_equal(outcome.result.positions[rejoined, KILLED], start)
    assert not np.array_equal(reference.amount, driver.run(run, lost={KILLED: lost}).amount)
