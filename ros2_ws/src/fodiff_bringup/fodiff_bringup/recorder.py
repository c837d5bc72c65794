"""Record every topic of the graph to an MCAP bag (rosbag2 layout), as raw CDR bytes.

The PyPI environment has no rosbag2, so the recorder subscribes with ``raw=True`` and writes
the bytes as they came with the rosbags library (MCAP storage). New topics are picked up as
they appear; each is subscribed with its publisher's durability so transient-local topics
deliver what was published before the match. Messages are stamped with simulated time (the
latest /clock), which makes a bag replayable on simulated time and the same for any
process layout (messages that carry a stamp are recorded at it). A bag is never
overwritten.
"""

from __future__ import annotations

import struct
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from fodiff_ros.graph import CLOCK_TOPIC, Topic
from fodiff_ros.introspection import matching_qos, message_class
from fodiff_ros.qos import with_depth
from fodiff_ros.wire import fodiff_typestore
from rclpy.node import Node
from rclpy.qos import QoSProfile
from rclpy.serialization import deserialize_message
from rosbags.interfaces import Connection
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.rosbag2.storage_mcap import McapWriter
from rosgraph_msgs.msg import Clock

from fodiff_bringup.bag_recovery import CHUNK_SECONDS

# Types whose CDR starts with their stamp (a std_msgs/Header, or /clock's Time): the recorder
# stamps them with it, so a bag's timestamps never depend on the order messages arrive in.
STAMPED_TYPES = frozenset(
    {
        "fodiff_msgs/msg/FieldState",
        "fodiff_msgs/msg/ActuatorState",
        "fodiff_msgs/msg/SprayCommand",
        "fodiff_msgs/msg/CoverageState",
        "fodiff_msgs/msg/RunEvent",
        "sensor_msgs/msg/Image",
        "rosgraph_msgs/msg/Clock",
    }
)
_STAMP = struct.Struct("iI")  # sec, nanosec after the 4-byte CDR encapsulation header
DISCOVERY_PERIOD = 0.25  # wall seconds between looks for new topics
RECORDER_DEPTH = 1000  # messages a subscription may hold while the recorder is busy
SCENARIO_KEY = "fodiff.scenario"  # bag custom data: the run's scenario as a parameter file


class RecorderNode(Node):
    """Writes every message on every topic to a new MCAP bag at ``path``."""

    def __init__(
        self,
        path: str | Path,
        topics: Mapping[str, Topic] | None = None,
        scenario_yaml: str | None = None,
        *,
        discover_new: bool = True,
        **kwargs: Any,
    ) -> None:
        """Open the bag; subscribe at once to ``topics`` (name -> Topic), later to any other.

        ``scenario_yaml`` (the run's parameter file) is stored as the bag's custom data
        ``fodiff.scenario``, so that the bag can be read back without knowing the scenario.
        With ``discover_new`` false only ``topics`` are recorded.
        """
        super().__init__("fodiff_recorder", **kwargs)
        self.path = Path(path)
        self.scenario_yaml = scenario_yaml
        self.typestore = fodiff_typestore()
        self.writer: Writer | None = Writer(
            self.path, version=9, storage_plugin=StoragePlugin.MCAP
        )
        self.writer.open()
        self.connections: dict[str, Connection] = {}
        self.stamped: set[str] = set()  # topics recorded at their messages' own stamps
        self.skipped: set[str] = set()
        self.sim_time_ns = 0
        self._chunk_start_ns = 0  # simulated time the open MCAP chunk began at
        self._raw_subscriptions: list[Any] = []
        for topic in (topics or {}).values():
            self._record(topic.name, topic.type_name, with_depth(topic.qos, RECORDER_DEPTH))
        if discover_new:
            self.discover()
            self.create_timer(DISCOVERY_PERIOD, self.discover)

    def discover(self) -> None:
        """Subscribe to every topic not yet recorded."""
        if self.writer is None:
            return
        for topic, types in self.get_topic_names_and_types():
            if topic in self.connections or topic in self.skipped:
                continue
            type_name = types[0]
            if type_name not in self.typestore.types:
                self.skipped.add(topic)
                self.get_logger().warning(f"not recording {topic}: unknown type {type_name}")
                continue
            qos = matching_qos(self, topic, depth=RECORDER_DEPTH)
            if qos is None:
                continue  # only subscribers so far: the offered QoS is unknown yet
            self._record(topic, type_name, qos)

    def _record(self, topic: str, type_name: str, qos: QoSProfile) -> None:
        assert self.writer is not None
        self.connections[topic] = self.writer.add_connection(
            topic, type_name, typestore=self.typestore
        )
        if type_name in STAMPED_TYPES:
            self.stamped.add(topic)
        on_message = self._on_clock if topic == CLOCK_TOPIC else self._on_message
        self._raw_subscriptions.append(
            self.create_subscription(
                message_class(type_name),
                topic,
                lambda data: on_message(topic, data),
                qos,
                raw=True,
            )
        )

    def _on_clock(self, topic: str, data: bytes) -> None:
        clock = deserialize_message(data, Clock).clock
        self.sim_time_ns = max(self.sim_time_ns, clock.sec * 1_000_000_000 + clock.nanosec)
        if self.sim_time_ns - self._chunk_start_ns >= round(CHUNK_SECONDS * 1e9):
            self._close_chunk()
        self._on_message(topic, data)

    def _close_chunk(self) -> None:
        """Write the open MCAP chunk to the file: a crash from now on cannot lose it.

        rosbags' MCAP writer closes a chunk only at 1 MiB, which can hold seconds of a run;
        its ``close_chunk`` is public, so the recorder closes one every CHUNK_SECONDS.
        """
        self._chunk_start_ns = self.sim_time_ns
        storage = None if self.writer is None else self.writer.storage
        if isinstance(storage, McapWriter) and storage.chunk.bio.tell():
            storage.close_chunk()
            storage.bio.flush()

    def _on_message(self, topic: str, data: bytes) -> None:
        if self.writer is None:
            return  # closed: the run is over
        timestamp = self.sim_time_ns
        if topic in self.stamped and len(data) >= 4 + _STAMP.size:
            order = "<" if data[1] == 1 else ">"  # CDR_LE or CDR_BE
            sec, nanosec = struct.unpack_from(order + _STAMP.format, data, 4)
            timestamp = max(0, sec * 1_000_000_000 + nanosec)
        self.writer.write(self.connections[topic], timestamp, data)

    def recorded(self, topic: str) -> int:
        """Messages written so far on ``topic`` (a fully qualified name)."""
        connection = self.connections.get(topic)
        if connection is None or self.writer is None:
            return 0
        return self.writer.counts[connection.id]

    def close(self) -> None:
        """Finish the bag (metadata.yaml); the bag is whole after this."""
        if self.writer is not None:
            if self.scenario_yaml is not None:
                self.writer.set_custom_data(SCENARIO_KEY, self.scenario_yaml)
            self.writer.close()
            self.writer = None
