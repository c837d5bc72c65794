"""fodiff_msgs: every message builds, survives CDR, and crosses nodes and processes intact."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
import rclpy
from fodiff_testing.processes import stop
from fodiff_testing.waiting import spin_until
from rclpy.executors import SingleThreadedExecutor
from rclpy.serialization import deserialize_message, serialize_message
from sample_messages import SAMPLES

pytestmark = pytest.mark.ros


@pytest.mark.parametrize("name", sorted(SAMPLES))
def test_message_survives_cdr_round_trip(name: str) -> None:
    original = SAMPLES[name]()
    data = serialize_message(original)
    restored = deserialize_message(data, type(original))
    assert restored == original
    assert restored is not original
    # (No byte comparison of a re-serialisation: CDR alignment padding is not initialised.)


def test_field_state_keeps_float64_bits() -> None:
    original = SAMPLES["FieldState"]()
    original.concentration = [1e-300, -0.0, 1.0 / 3.0, 2.0**-1074]
    restored = deserialize_message(serialize_message(original), type(original))
    assert [v.hex() for v in restored.concentration] == [
        v.hex() for v in original.concentration
    ]


def _subscribe_all(node: Any) -> dict[str, list[Any]]:
    received: dict[str, list[Any]] = {name: [] for name in SAMPLES}
    for name, make in SAMPLES.items():
        node.create_subscription(
            type(make()), f"roundtrip/{name}", received[name].append, 10
        )
    return received


def test_messages_cross_between_two_nodes_in_one_process(rclpy_context: Any) -> None:
    talker = rclpy.create_node("fodiff_talker", context=rclpy_context)
    listener = rclpy.create_node("fodiff_listener", context=rclpy_context)
    executor = SingleThreadedExecutor(context=rclpy_context)
    executor.add_node(talker)
    executor.add_node(listener)
    received = _subscribe_all(listener)
    publishers = {
        name: talker.create_publisher(type(make()), f"roundtrip/{name}", 10)
        for name, make in SAMPLES.items()
    }

    def publish_and_check() -> bool:
        for name, publisher in publishers.items():
            if not received[name]:
                publisher.publish(SAMPLES[name]())
        return all(received.values())

    assert spin_until(executor, publish_and_check), {k: len(v) for k, v in received.items()}
    for name, messages in received.items():
        assert messages[0] == SAMPLES[name](), name
    executor.shutdown()


def test_messages_cross_between_two_processes(rclpy_context: Any) -> None:
    peer = subprocess.Popen(
        [sys.executable, str(Path(__file__).with_name("peer_publisher.py")), "30"],
        env=dict(os.environ),
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
    )
    try:
        listener = rclpy.create_node("fodiff_listener", context=rclpy_context)
        executor = SingleThreadedExecutor(context=rclpy_context)
        executor.add_node(listener)
        received = _subscribe_all(listener)
        arrived = spin_until(executor, lambda: all(received.values()), timeout=25.0)
        assert arrived, {k: len(v) for k, v in received.items()}
        for name, messages in received.items():
            assert messages[0] == SAMPLES[name](), name
        executor.shutdown()
    finally:
        stop(peer)
