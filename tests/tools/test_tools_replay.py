"""replay: a recorded bag's messages come back on their topics, every one, unchanged."""

from __future__ import annotations

import signal
import subprocess
import sys
from functools import partial
from typing import Any

import numpy as np
import pytest
from fodiff_bringup.bag import messages
from fodiff_bringup.replay import OTHER_TOPICS, replay, topic_qos
from fodiff_msgs.msg import CoverageState, FieldState
from fodiff_ros.graph import CLOCK_TOPIC, COVERAGE_STATE_TOPIC, FIELD_STATE_TOPIC, spray_topic
from fodiff_ros.qos import LOCKSTEP, with_depth
from fodiff_testing.processes import SCRIPTS, stop
from fodiff_testing.waiting import spin_until
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from tools_support import PROCESS_TIMEOUT, Recorded


def test_replay_gives_lockstep_topics_the_graphs_transient_local_qos() -> None:
    qos = topic_qos([CLOCK_TOPIC, FIELD_STATE_TOPIC, spray_topic(5), "/other"])
    assert qos[FIELD_STATE_TOPIC] == LOCKSTEP
    assert qos[spray_topic(5)].durability == DurabilityPolicy.TRANSIENT_LOCAL
    assert qos[CLOCK_TOPIC].durability == DurabilityPolicy.VOLATILE
    assert qos["/other"] == OTHER_TOPICS


@pytest.mark.alone  # every /clock sample of a depth-1 writer: a busy CPU drops some
def test_replay_republishes_every_field_state_and_clock_of_the_bag(
    recorded: Recorded, rclpy_context: Any
) -> None:
    expected = {
        m.step: m for topic, _, m in messages(recorded.bag) if topic == FIELD_STATE_TOPIC
    }
    clocks = [m.clock for topic, _, m in messages(recorded.bag) if topic == CLOCK_TOPIC]
    node = Node("replay_listener", context=rclpy_context)
    executor = SingleThreadedExecutor(context=rclpy_context)
    executor.add_node(node)
    fields: list[FieldState] = []
    ticks: list[Clock] = []
    deep = with_depth(LOCKSTEP, 2000)
    node.create_subscription(FieldState, FIELD_STATE_TOPIC, fields.append, deep)
    node.create_subscription(
        Clock,
        CLOCK_TOPIC,
        ticks.append,
        QoSProfile(depth=2000, reliability=ReliabilityPolicy.RELIABLE),
    )
    player = subprocess.Popen(
        [
            sys.executable, str(SCRIPTS / "replay.py"), str(recorded.bag), "--rate", "4",
            "--wait-for", FIELD_STATE_TOPIC, CLOCK_TOPIC, "--wait-timeout", "20",
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        spin_until(
            executor,
            lambda: (len(fields) >= len(expected) and len(ticks) >= len(clocks))
            or player.poll() not in (None, 0),
            timeout=PROCESS_TIMEOUT,
        )
        _, stderr = player.communicate(timeout=PROCESS_TIMEOUT)
        spin_until(executor, lambda: False, timeout=0.2)  # anything still on its way
    finally:
        stop(player, timeout=PROCESS_TIMEOUT)
        executor.shutdown()
        node.destroy_node()
    assert player.returncode == 0, stderr
    assert [m.step for m in fields] == sorted(expected)  # every one, once, in order
    for message in fields:
        original = expected[message.step]
        assert message.header.stamp == original.header.stamp
        assert message.amount == original.amount
        assert message.l2_norm_nodal == original.l2_norm_nodal
        assert np.array_equal(
            np.asarray(message.concentration), np.asarray(original.concentration)
        )
    assert len(ticks) == len(clocks) > 0
    assert [c.clock for c in ticks] == clocks


@pytest.mark.alone  # every /clock sample of a depth-1 writer: a busy CPU drops some
def test_replay_plays_only_the_chosen_topics_and_the_clock(
    recorded: Recorded, rclpy_context: Any
) -> None:
    counts = {FIELD_STATE_TOPIC: 0, COVERAGE_STATE_TOPIC: 0, CLOCK_TOPIC: 0}
    in_bag = dict.fromkeys(counts, 0)
    for topic, _, _ in messages(recorded.bag):
        if topic in in_bag:
            in_bag[topic] += 1
    node = Node("replay_filter_listener", context=rclpy_context)
    executor = SingleThreadedExecutor(context=rclpy_context)
    executor.add_node(node)
    deep = with_depth(LOCKSTEP, 2000)
    volatile = QoSProfile(depth=2000, reliability=ReliabilityPolicy.RELIABLE)
    for topic, kind, qos in (
        (FIELD_STATE_TOPIC, FieldState, deep),
        (COVERAGE_STATE_TOPIC, CoverageState, deep),
        (CLOCK_TOPIC, Clock, volatile),
    ):
        node.create_subscription(kind, topic, partial(_count, counts, topic), qos)
    try:
        code = replay(
            recorded.bag,
            rate=0.0,
            topics=[COVERAGE_STATE_TOPIC],
            wait_for=[COVERAGE_STATE_TOPIC, CLOCK_TOPIC],
            wait_timeout=20.0,
            context=rclpy_context,
        )  # returns once the subscribers acknowledged every message
        spin_until(executor, lambda: counts[COVERAGE_STATE_TOPIC] >= in_bag[COVERAGE_STATE_TOPIC])
        spin_until(executor, lambda: counts[CLOCK_TOPIC] >= in_bag[CLOCK_TOPIC])
    finally:
        executor.shutdown()
        node.destroy_node()
    assert code == 0
    assert counts == {**in_bag, FIELD_STATE_TOPIC: 0}


def _count(counts: dict[str, int], topic: str, _message: Any) -> None:
    counts[topic] += 1


def test_replay_stops_cleanly_on_ctrl_c(recorded: Recorded, rclpy_context: Any) -> None:
    node = Node("replay_interrupt_listener", context=rclpy_context)
    executor = SingleThreadedExecutor(context=rclpy_context)
    executor.add_node(node)
    fields: list[FieldState] = []
    node.create_subscription(FieldState, FIELD_STATE_TOPIC, fields.append, LOCKSTEP)
    player = subprocess.Popen(
        [sys.executable, str(SCRIPTS / "replay.py"), str(recorded.bag), "--loop", "--rate", "1"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert spin_until(executor, lambda: bool(fields), timeout=PROCESS_TIMEOUT)
        player.send_signal(signal.SIGINT)
        _, stderr = player.communicate(timeout=PROCESS_TIMEOUT)
    finally:
        stop(player, timeout=PROCESS_TIMEOUT)
        executor.shutdown()
        node.destroy_node()
    assert player.returncode == 130
    assert "replay: interrupted" in stderr
    assert "Traceback" not in stderr
