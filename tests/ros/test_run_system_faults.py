"""run_system.py --processes when a node is killed: a robot is lost and the run goes on; the
field's death ends the run with code 1, every process ended, the bag whole up to there."""

from __future__ import annotations

import os
import signal
import subprocess
from pathlib import Path

import pytest
from fodiff_bringup.bag import read_run, run_events
from fodiff_bringup.report_inputs import load_bag
from fodiff_core.scenario import preset
from fodiff_ros.events import EventKind, robot_changes
from fodiff_ros.graph import FIELD_NODE
from fodiff_testing.interrupting import run_and_act
from fodiff_testing.processes import process_table

pytestmark = [pytest.mark.ros, pytest.mark.slow]

DURATION = 3.0
TIMEOUT = 1.0


def children(pid: int) -> dict[str, int]:
    """The node processes ``pid`` started, by node module (``field``, ``actuator_1``, ...)."""
    found = {}
    for child, fields in process_table():
        if int(fields[1]) != pid:
            continue
        try:
            command = Path(f"/proc/{child}/cmdline").read_bytes().decode().split("\0")
        except OSError:
            continue
        if "-m" in command:
            name = command[command.index("-m") + 1].rpartition(".")[2].removesuffix("_node")
            if "--id" in command:
                name = f"{name}_{command[command.index('--id') + 1]}"
            found[name] = child
    return found


def run_and_kill(bag: Path, victim: str) -> tuple[subprocess.CompletedProcess[str], list[int]]:
    """run_system.py --processes, SIGKILL of the node ``victim`` once t = 1 s is simulated."""
    nodes: list[int] = []

    def kill(process: subprocess.Popen[str]) -> None:
        started = children(process.pid)
        nodes.extend(started.values())
        os.kill(started[victim], signal.SIGKILL)

    arguments = [
        "--processes", "--duration", str(DURATION), "--realtime-factor", "1",
        "--timeout", str(TIMEOUT), "--bag", str(bag),
    ]
    return run_and_act("run_system.py", arguments, "t =   1.0", kill), nodes


def killed_run(
    tmp_path: Path, victim: str, exit_code: int
) -> tuple[subprocess.CompletedProcess[str], list[int], Path]:
    """``run_and_kill`` into a new bag; checks the launcher's exit code and what it says."""
    bag = tmp_path / "bag"
    result, nodes = run_and_kill(bag, victim)
    assert nodes, result.stderr
    assert result.returncode == exit_code, result.stderr
    assert f"run_system: {victim} ended early (killed by SIGKILL)" in result.stderr
    return result, nodes, bag


def table_times(stdout: str) -> list[float]:
    return [float(line.split()[0]) for line in stdout.splitlines()[1:] if line.strip()]


def test_run_system_goes_on_when_an_actuator_is_killed_and_names_the_lost_robot(
    tmp_path: Path,
) -> None:
    result, _, bag = killed_run(tmp_path, "actuator_1", 0)
    assert "run_system: robot 1 lost at step" in result.stderr
    assert table_times(result.stdout) == [1.0, 2.0, 3.0]
    # the loss is in the bag, on the report's figures, and the bag gives the whole run
    changes = robot_changes(run_events(bag, 4))
    assert [(event.kind, event.robot_id, event.node) for event in changes] == [
        (EventKind.LOST, 1, FIELD_NODE)
    ]
    assert f"robot 1 lost at step {changes[0].step} " in result.stderr
    series = load_bag(bag)
    assert changes[0] in series.events
    assert series.result is not None
    assert series.result.n_steps == round(DURATION / preset("static").field.dt)


def test_run_system_ends_with_code_1_when_the_field_is_killed(tmp_path: Path) -> None:
    result, nodes, bag = killed_run(tmp_path, "field", 1)
    assert "the run did not complete: steps 0.." in result.stderr
    # no row for a time that was not simulated
    times = table_times(result.stdout)
    assert times
    assert max(times) < DURATION
    assert all(time > 0.0 for time in times)
    # every process ended
    alive = {pid for pid, _ in process_table()}
    assert not alive & set(nodes)
    # the bag is whole up to the kill: it opens and reads into the steps simulated
    recorded = read_run(bag, preset("static"))
    assert 1.0 <= recorded.t[-1] < DURATION
    assert recorded.n_steps == round(recorded.t[-1] / preset("static").field.dt)
