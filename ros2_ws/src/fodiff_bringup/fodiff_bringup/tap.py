"""Tap every topic of the graph as raw CDR bytes, stamped with simulated time.

The PyPI environment has no rosbag2 and no foxglove_bridge, so the recorder and the live
Foxglove view both subscribe with ``raw=True`` and hand on the bytes as they came, without
decoding them. New topics are picked up as they appear; each is subscribed with its
publisher's durability so transient-local topics deliver what was published before the match.
Every message is stamped with the latest ``/clock`` (simulated time), which makes what a tap
writes the same for any process layout. A tap subscribes to the topics it :meth:`wants`
(the recorder: all; the live view: those a client watches), looked at again every
DISCOVERY_PERIOD, and leaves those it no longer wants.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Mapping
from typing import Any

from fodiff_ros.graph import CLOCK_TOPIC, Topic
from fodiff_ros.introspection import matching_qos, message_class
from fodiff_ros.qos import with_depth
from fodiff_ros.wire import fodiff_typestore
from rclpy.node import Node
from rclpy.qos import QoSProfile
from rclpy.serialization import deserialize_message
from rclpy.subscription import Subscription
from rosgraph_msgs.msg import Clock

DISCOVERY_PERIOD = 0.25  # wall seconds between looks for new topics and wanted ones
TAP_DEPTH = 1000  # messages a subscription may hold while the tap is busy


class TopicTap(Node):
    """Raw subscriptions to the graph's topics; subclasses say where the bytes go.

    A subclass sets up its output, then calls :meth:`tap` with the topics it knows already;
    :meth:`open_topic` is called once per topic as it is found, :meth:`take` with every
    message, :meth:`on_clock` with every new simulated time.
    """

    def __init__(self, name: str, **kwargs: Any) -> None:
        super().__init__(name, **kwargs)
        self.typestore = fodiff_typestore()
        self.found: dict[str, tuple[str, QoSProfile]] = {}  # topic -> its type and QoS
        self.skipped: set[str] = set()
        self.sim_time_ns = 0
        self.taken: Counter[str] = Counter()  # topic -> messages handed to the output
        self.subscribed: dict[str, Subscription[Any]] = {}  # topic -> its raw subscription
        self.discover_new = True  # whether topics beyond those given to tap() are found

    @property
    def active(self) -> bool:
        """False once the output is closed; messages arriving after are dropped."""
        return True

    def open_topic(self, topic: str, type_name: str) -> None:
        """Prepare the output for ``topic`` of type ``type_name``."""
        raise NotImplementedError

    def take(self, topic: str, time_ns: int, data: bytes) -> None:
        """One message of ``topic``: its CDR bytes at simulated time ``time_ns``."""
        raise NotImplementedError

    def on_clock(self, time_ns: int) -> None:
        """The simulated time advanced to ``time_ns`` (called before the clock's ``take``)."""

    def wants(self, topic: str) -> bool:
        """True if the tap is to subscribe to ``topic`` (a found one) now."""
        return True

    def tap(self, topics: Mapping[str, Topic], *, discover_new: bool = True) -> None:
        """Find ``topics`` (name -> Topic) at once, later any other that appears (unless
        ``discover_new`` is false); subscribe to those wanted."""
        for topic in topics.values():
            self._find(topic.name, topic.type_name, with_depth(topic.qos, TAP_DEPTH))
        self.discover_new = discover_new
        self.discover()
        self.create_timer(DISCOVERY_PERIOD, self.discover)

    def discover(self) -> None:
        """Find the topics that appeared; subscribe to the wanted ones, leave the others."""
        if not self.active:
            return
        if self.discover_new:
            self._find_new()
        for topic, (type_name, qos) in self.found.items():
            wanted = self.wants(topic)
            if wanted and topic not in self.subscribed:
                self._subscribe(topic, type_name, qos)
            elif not wanted and topic in self.subscribed:
                self.destroy_subscription(self.subscribed.pop(topic))

    def _find_new(self) -> None:
        for topic, types in self.get_topic_names_and_types():
            if topic in self.found or topic in self.skipped:
                continue
            type_name = types[0]
            if type_name not in self.typestore.types:
                self.skipped.add(topic)
                self.get_logger().warning(f"not tapping {topic}: unknown type {type_name}")
                continue
            qos = matching_qos(self, topic, depth=TAP_DEPTH)
            if qos is None:
                continue  # only subscribers so far: the offered QoS is unknown yet
            self._find(topic, type_name, qos)

    def _find(self, topic: str, type_name: str, qos: QoSProfile) -> None:
        self.open_topic(topic, type_name)
        self.found[topic] = (type_name, qos)

    def _subscribe(self, topic: str, type_name: str, qos: QoSProfile) -> None:
        on_message = self._on_clock if topic == CLOCK_TOPIC else self._on_message
        self.subscribed[topic] = self.create_subscription(
            message_class(type_name),
            topic,
            lambda data: on_message(topic, data),
            qos,
            raw=True,
        )

    def _on_clock(self, topic: str, data: bytes) -> None:
        clock = deserialize_message(data, Clock).clock
        time_ns = clock.sec * 1_000_000_000 + clock.nanosec
        if time_ns > self.sim_time_ns:
            self.sim_time_ns = time_ns
            if self.active:
                self.on_clock(time_ns)
        self._on_message(topic, data)

    def _on_message(self, topic: str, data: bytes) -> None:
        if self.active:
            self.take(topic, self.sim_time_ns, data)
            self.taken[topic] += 1
