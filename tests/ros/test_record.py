"""record.py records a graph started node by node: the same bag as run_system.py --bag."""

from __future__ import annotations

from collections import defaultdict
from pathlib import Path

import pytest
from fodiff_bringup.bag import read_run, records, topic_types
from fodiff_bringup.report_inputs import stored_scenario
from fodiff_core.scenario import scenario_yaml
from fodiff_ros.graph import graph_topics
from fodiff_ros.qos import LOCKSTEP
from fodiff_testing.by_hand import run_graph_by_hand
from fodiff_testing.processes import run_script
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
    assert run_graph_by_hand(parameters, by_hand, timeout=WAIT) == [0] * 7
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
