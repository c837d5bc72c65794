"""Writer pinning decides from the ROS graph's view of each writer, which lags behind messages."""

from __future__ import annotations

from collections import deque
from types import SimpleNamespace
from typing import Any

import pytest
from fodiff_ros.pinning import UNKNOWN_NODE, WriterPins

TOPIC = "/actuator_8/spray"
ROBOT, IMPOSTOR = b"\x01" * 16, b"\x02" * 16


class _Graph:
    """A node whose graph lists the writers of TOPIC with the node names given."""

    def __init__(self) -> None:
        self.writers: dict[bytes, str] = {}

    def get_publishers_info_by_topic(self, topic: str) -> list[Any]:
        assert topic == TOPIC
        return [SimpleNamespace(endpoint_gid=g, node_name=n) for g, n in self.writers.items()]


def _pins(graph: _Graph, monkeypatch: pytest.MonkeyPatch) -> WriterPins:
    pins = WriterPins(graph)  # type: ignore[arg-type]
    pins._expected[TOPIC] = "actuator_8"
    pins._pending[TOPIC] = deque()
    monkeypatch.setattr(pins, "_writer", lambda topic, data: data[:16])  # the GID leads
    return pins


def test_a_writer_whose_node_the_graph_does_not_know_yet_is_taken_not_pinned(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    graph = _Graph()
    pins = _pins(graph, monkeypatch)
    graph.writers[ROBOT] = UNKNOWN_NODE  # the endpoint is discovered, its node not yet
    assert pins.refusal(TOPIC, ROBOT + b"spray 0") is None
    assert TOPIC not in pins.pinned
    graph.writers[ROBOT] = "actuator_8"  # the node's announcement has arrived
    assert pins.refusal(TOPIC, ROBOT + b"spray 1") is None
    assert pins.pinned[TOPIC] == ROBOT
    graph.writers[IMPOSTOR] = "impostor"
    refusal = pins.refusal(TOPIC, IMPOSTOR + b"rate -50")
    assert refusal == f"writer {IMPOSTOR.hex()} belongs to node 'impostor', not 'actuator_8'"
