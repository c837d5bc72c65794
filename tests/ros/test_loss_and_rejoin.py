"""A robot killed for real is lost, its restart rejoins, and the driver agrees bit for bit,
whether the restart comes up after the loss is declared or before."""

from __future__ import annotations

import dataclasses
import os
import signal
import subprocess
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import rclpy
from fodiff_bringup.launch import child_environment, node_commands, run_processes
from fodiff_core import driver
from fodiff_core.scenario import Scenario, preset, scenario_yaml
from fodiff_core.system import FieldSnapshot
from fodiff_ros.events import EventKind, robot_changes
from fodiff_ros.graph import COORDINATOR_NODE, FIELD_NODE, actuator_node, spray_topic
from fodiff_ros.lockstep_node import EXIT_OK
from fodiff_testing.processes import process_table, stop
from fodiff_testing.runs import assert_identical

pytestmark = [pytest.mark.ros, pytest.mark.slow]

# lockstep.timeout: the stall a loss costs is 2 T of wall time. With 4 s the restart is up,
# as a rule, before its old self is declared lost (3 T after the kill at most).
TIMEOUT = 4.0
KILLED = 2
KILL_STEP = 300  # t = 1.5 s, control on since t = 1.0 s


def scenario(duration: float) -> Scenario:
    static = preset("static")
    return dataclasses.replace(static, run=dataclasses.replace(static.run, duration=duration))


def actuator_pid(robot_id: int, restart: int) -> int | None:
    """The PID of the actuator process of ``robot_id`` this process started, but ``restart``."""
    for pid, fields in process_table():
        if int(fields[1]) != os.getpid() or pid == restart:
            continue
        try:
            command = Path(f"/proc/{pid}/cmdline").read_bytes().split(b"\0")
        except OSError:
            continue
        if b"--id" in command and command[command.index(b"--id") + 1] == str(robot_id).encode():
            return pid
    return None


def run_with_restart(
    tmp_path: Path,
    timeout: float,
    restart_arguments: list[str],
    kill_now: Callable[[FieldSnapshot, bool], bool],
) -> Any:
    """Run the static scenario with robot KILLED restarted, its first process killed.

    The restart starts when ``kill_now(snapshot, False)`` or at the kill if that never
    holds; the first process is killed at the first FieldState for which
    ``kill_now(snapshot, True)`` holds (True: the restart runs). Returns the outcome, checked:
    complete, exit 0, the restart ran to the end, the driver's numbers.
    """
    run = scenario(8.0)
    parameters = tmp_path / "scenario.yaml"
    parameters.write_text(scenario_yaml(run), encoding="utf-8")
    arguments = ["-p", f"lockstep.timeout:={timeout}"]
    restart = node_commands(parameters, [KILLED], arguments + restart_arguments)[
        actuator_node(KILLED)
    ]
    restarted: list[subprocess.Popen[bytes]] = []
    killed: list[int] = []

    def kill_and_restart(snapshot: FieldSnapshot) -> None:
        if killed:
            return
        if not restarted and kill_now(snapshot, False):
            restarted.append(subprocess.Popen(restart, env=child_environment()))
        if restarted and kill_now(snapshot, True):
            pid = actuator_pid(KILLED, restarted[0].pid)
            assert pid is not None
            os.kill(pid, signal.SIGKILL)
            killed.append(snapshot.step)

    try:
        outcome = run_processes(
            run,
            ros_arguments=arguments,
            field_arguments=["-p", "realtime_factor:=1.0"],
            progress=kill_and_restart,
            wall_timeout=240.0,
        )
        assert killed, "the first process was never killed"
        assert restarted[0].wait(timeout=30.0) == EXIT_OK  # the rejoined robot ran to the end
    finally:
        for process in restarted:
            stop(process)
    assert outcome.complete, outcome.failures
    assert outcome.failures == []
    assert outcome.exit_code == 0
    assert outcome.robot_exits == [f"{actuator_node(KILLED)} ended early (killed by SIGKILL)"]
    assert_agrees_with_the_driver(run, outcome, killed[0])
    return outcome


def assert_agrees_with_the_driver(run: Scenario, outcome: Any, kill_step: int) -> None:
    """One loss and one rejoin of robot KILLED, replayed bit for bit by the driver."""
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
    assert kill_step <= lost < rejoined < run.n_steps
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


def test_killed_actuator_is_lost_its_restart_rejoins_and_the_driver_agrees(
    tmp_path: Path,
) -> None:
    run_with_restart(tmp_path, TIMEOUT, [], lambda snapshot, _: snapshot.step >= KILL_STEP)


def test_a_restart_announced_before_the_loss_is_held_until_it_and_rejoins(
    tmp_path: Path, rclpy_context: Any
) -> None:
    # The order forced: the restart starts with the run and announces itself while its old
    # self still steps (its duplicate check is off: it would rightly see the old one), and
    # the old one is killed only then. The coordinator holds the announcement until the
    # loss, whatever the timeout. (With 2 s, under load 20, the coordinator declared the loss
    # 3 s late and the field, waiting 2 T, lost every robot: a margin of the waits, not of
    # the rejoin.)
    watcher = rclpy.create_node("restart_watcher", context=rclpy_context)
    announced: list[int] = []

    def kill_now(snapshot: FieldSnapshot, restart_runs: bool) -> bool:
        if not restart_runs:
            return True  # start the restart at once
        if not announced and watcher.count_publishers(spray_topic(KILLED)) > 1:
            announced.append(snapshot.step)  # its spray publisher: it has announced
        return bool(announced) and snapshot.step >= KILL_STEP

    try:
        outcome = run_with_restart(tmp_path, TIMEOUT, ["-p", "duplicate_check:=0.0"], kill_now)
    finally:
        watcher.destroy_node()
    assert announced
    lost = robot_changes(outcome.events)[0].step
    # seen announced at a step at which the old self still stepped (it is killed only
    # after that): before its loss, which is declared at that step at the earliest
    assert announced[0] <= lost
