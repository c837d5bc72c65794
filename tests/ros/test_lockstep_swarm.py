"""Swarms on the graph: 16 and 64 robots give the headless driver's numbers bit for bit.

In one process the actuator nodes share one batch (a row each); between processes each
node steps its own robot.
"""

from __future__ import annotations

import dataclasses
import time
from collections import Counter
from functools import cache
from pathlib import Path

import numpy as np
import pytest
from fodiff_bringup.bag import read_run, records
from fodiff_bringup.launch import run_in_process, run_processes
from fodiff_core import driver
from fodiff_core.driver import RunResult
from fodiff_core.scenario import Scenario, preset, swarm
from fodiff_core.system import BatchRow
from fodiff_ros.graph import (
    COVERAGE_STATE_TOPIC,
    FIELD_STATE_TOPIC,
    actuator_state_topic,
    spray_topic,
)
from fodiff_ros.lockstep_node import LockstepNode
from fodiff_testing.runs import SHORT_DURATION, assert_identical

pytestmark = pytest.mark.ros

# One process per node: 18 processes on this machine's 2 cores. The run crosses t_on
# (k = 250) and the first coverage refresh; generous waits, as the machine is shared.
PROCESSES_DURATION = 1.08
SLOW_WAITS = ("-p", "lockstep.timeout:=30.0", "-p", "lockstep.startup_timeout:=300.0")


@cache
def swarm_scenario(count: int, duration: float = SHORT_DURATION) -> Scenario:
    """The static scenario with ``count`` robots on a regular grid, cut to ``duration``."""
    static = preset("static")
    return dataclasses.replace(
        swarm(static, count), run=dataclasses.replace(static.run, duration=duration)
    )


@cache
def reference(count: int, duration: float = SHORT_DURATION) -> RunResult:
    """The headless driver's run of ``swarm_scenario(count, duration)``."""
    return driver.run(swarm_scenario(count, duration))


@pytest.mark.parametrize("count", [16, 64])
def test_swarm_in_one_process_equals_headless_driver(count: int) -> None:
    graph: list[LockstepNode] = []
    outcome = run_in_process(swarm_scenario(count), wall_timeout=300.0, on_built=graph.extend)
    assert outcome.complete, outcome.failures
    # every actuator node stepped its row of one shared batch
    cores = [getattr(node, "core", None) for node in graph]
    rows = [core for core in cores if isinstance(core, BatchRow)]
    assert sorted(row.robot_id for row in rows) == list(range(count))
    assert len({id(row.shared) for row in rows}) == 1
    assert outcome.failures == []
    assert_identical(outcome.result, reference(count))
    # guard: every robot moved and sprayed after t_on, so the identity is not of zeros
    result = reference(count)
    assert not np.isnan(result.positions).any()
    assert np.all(np.any(result.positions[-1] != result.positions[0], axis=1))
    assert np.all(result.spray_rates[251:] < 0)


def test_a_bag_of_sixteen_robots_in_one_process_holds_every_topics_messages(
    tmp_path: Path,
) -> None:
    # On the bus the robots' messages reach the field and the coordinator as bundles; over
    # DDS every node still publishes each of its messages for the recorder.
    bag, graph = tmp_path / "swarm_bag", list[LockstepNode]()
    scenario = swarm_scenario(16)
    outcome = run_in_process(scenario, bag=bag, wall_timeout=300.0, on_built=graph.extend)
    assert outcome.complete, outcome.failures
    held = Counter(topic for topic, _, _ in records(bag))
    sent: Counter[str] = sum((node.sent for node in graph), Counter())
    lockstep = [FIELD_STATE_TOPIC, COVERAGE_STATE_TOPIC]
    lockstep += [topic(i) for i in range(16) for topic in (actuator_state_topic, spray_topic)]
    for topic in lockstep:  # steps 0 to n of every lockstep topic, each once
        assert held[topic] == sent[topic] == scenario.n_steps + 1, topic
    assert all(held[topic] == count for topic, count in sent.items())
    assert_identical(read_run(bag, scenario), reference(16))


@pytest.mark.slow
def test_sixteen_robots_one_process_per_node_equal_headless_driver() -> None:
    start = time.monotonic()
    outcome = run_processes(
        swarm_scenario(16, PROCESSES_DURATION), ros_arguments=SLOW_WAITS, wall_timeout=900.0
    )
    assert outcome.failures == []
    assert outcome.complete
    assert_identical(outcome.result, reference(16, PROCESSES_DURATION))
    print(f"16 robots, one process per node: {time.monotonic() - start:.1f} s wall")
