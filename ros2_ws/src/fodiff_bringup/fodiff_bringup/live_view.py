"""The live view: the graph's topics, as they are published, to a Foxglove server.

A :class:`~fodiff_bringup.tap.TopicTap` like the recorder: in the launcher's process beside
the monitor (``run_system.py --foxglove``), or alone for a graph started by hand
(``scripts/foxglove_bridge.py``). It forwards the CDR bytes it receives and decodes nothing
but ``/clock``, whose time it broadcasts.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from typing import Any

from fodiff_ros.graph import Topic, graph_topics

from fodiff_bringup.foxglove_server import LiveServer
from fodiff_bringup.tap import TopicTap


def served_topics(robot_count: int) -> Iterator[tuple[str, str]]:
    """(topic, ROS type) of every topic the graph of ``robot_count`` robots publishes."""
    for topic in graph_topics(robot_count).values():
        yield topic.name, topic.type_name


class LiveViewNode(TopicTap):
    """Serves every message of every topic on ``server``, at its simulated time."""

    def __init__(self, server: LiveServer, topics: Mapping[str, Topic], **kwargs: Any) -> None:
        """Advertise and subscribe to ``topics`` (name -> Topic) at once, later to any other."""
        super().__init__("fodiff_live_view", **kwargs)
        self.server = server
        self.tap(topics)

    def open_topic(self, topic: str, type_name: str) -> None:
        self.server.advertise(topic, type_name)

    def take(self, topic: str, time_ns: int, data: bytes) -> None:
        self.server.log(topic, data, time_ns)

    def on_clock(self, time_ns: int) -> None:
        self.server.broadcast_time(time_ns)

    def destroy_node(self) -> None:
        """Tell the clients the last simulated time, then leave the graph."""
        self.server.flush_time()
        super().destroy_node()
