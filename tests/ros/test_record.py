"""record.py records a graph started node by node: the same bag as run_system.py --bag."""

from __future__ import annotations

import os
import subprocess
import sys
from collections import defaultdict
from pathlib import Path

import pytest
from fodiff_bringup.bag import read_run, records, topic_types
from fodiff_bringup.report_inputs import stored_scenario
from fodiff_core.scenario import scenario_yaml
from fodiff_ros.graph import graph_topics
from fodiff_ros.qos import LOCKSTEP
from fodiff_testing.processes import SCRIPTS, run_script, stop
from fodiff_testing.runs import assert_identical, headless, short

pytestmark = [pytest.mark.ros, pytest.mark.slow]

WAIT = 180.0  # wall seconds any process of this test may take


def lockstep_messages(bag: Path) -> dict[str, list[bytes]]:
    """The bytes of every message on the lockstep topics and /events, topic by topic."""
    lockstep = {name for name, topic in graph_topics(4).items() if topic.qos == LOCKSTEP}
    found: dict[str, list[bytes]] = defaultdict(list)
    for topic, _, data in records(bag, lockstep):
        found[topic].append(data)
    return dict(found)


def test_nodes_started_one_by_one_with_record_give_the_bag_of_run_system(tmp_path: Path) -> None:
    scenario = short("static")
    parameters = tmp_path / "scenario.yaml"
    parameters.write_text(scenario_yaml(scenario), encoding="utf-8")
    by_hand, launched = tmp_path / "by_hand", tmp_path / "launched"

    def start(script: str, *args: str) -> subprocess.Popen[bytes]:
        command = [sys.executable, str(SCRIPTS / script), *args]
        return subprocess.Popen(command, env=dict(os.environ))

    recorder = start("record.py", str(by_hand), "--scenario", str(parameters))
    nodes = [
        start("run_field.py", "--params", str(parameters), "--ros-args", "-p",
              "lockstep.listeners:=1"),
        start("run_coordinator.py", "--params", str(parameters)),
        *(start("run_actuator.py", "--id", str(i), "--params", str(parameters)) for i in range(4)),
    ]
    try:
        assert recorder.wait(timeout=WAIT) == 0
        assert [node.wait(timeout=WAIT) for node in nodes] == [0] * 6
    finally:
        for process in [recorder, *nodes]:
            stop(process)
    result = run_script(
        "run_system.py", "--processes", "--duration", str(scenario.run.duration),
        "--bag", str(launched), timeout=WAIT,
    )
    assert result.returncode == 0, result.stderr
    assert topic_types(by_hand) == topic_types(launched)
    assert lockstep_messages(by_hand) == lockstep_messages(launched)
    stored = stored_scenario(by_hand)
    assert stored is not None
    assert_identical(read_run(by_hand, stored), headless("static"))
