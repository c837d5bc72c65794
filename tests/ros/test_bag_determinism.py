"""Two runs of one scenario record the same bag, message by message (no wall-clock field)."""

from __future__ import annotations

from collections import defaultdict
from pathlib import Path

import pytest
from fodiff_bringup.bag import records
from fodiff_bringup.launch import run_in_process
from fodiff_ros.graph import graph_topics
from fodiff_ros.qos import LOCKSTEP
from fodiff_testing.runs import short

pytestmark = pytest.mark.ros


def by_topic(bag: Path) -> dict[str, list[tuple[int, bytes]]]:
    """(timestamp, bytes) of every message on the reliable topics, topic by topic."""
    reliable = {name for name, topic in graph_topics(4).items() if topic.qos == LOCKSTEP}
    found: dict[str, list[tuple[int, bytes]]] = defaultdict(list)
    for topic, timestamp, data in records(bag, reliable):
        found[topic].append((timestamp, data))
    return dict(found)


def test_two_runs_of_a_scenario_record_identical_bags(tmp_path: Path) -> None:
    bags = [tmp_path / "first", tmp_path / "second"]
    for bag in bags:
        outcome = run_in_process(short("static"), bag=bag, wall_timeout=120.0)
        assert outcome.complete, outcome.failures
    first, second = (by_topic(bag) for bag in bags)
    assert sorted(first) == sorted(second)
    assert len(first) >= 9  # field, coverage, four robots' states and sprays
    for topic, messages in first.items():
        assert messages == second[topic], topic
