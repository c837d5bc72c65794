"""Record every topic of the graph to an MCAP bag (rosbag2 layout), as raw CDR bytes.

The recorder is a :class:`~fodiff_bringup.tap.TopicTap`: it writes the bytes as they came
with the rosbags library (MCAP storage), stamped with simulated time (the latest /clock, or
the message's own stamp where it carries one), which makes a bag replayable on simulated time
and the same for any process layout. It closes an MCAP chunk every CHUNK_SECONDS of simulated
time, so a crash loses at most that much. A bag is never overwritten.
"""

from __future__ import annotations

import struct
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from fodiff_ros.graph import Topic
from rosbags.interfaces import Connection
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.rosbag2.storage_mcap import McapWriter

from fodiff_bringup.bag_recovery import CHUNK_SECONDS
from fodiff_bringup.tap import TopicTap

SCENARIO_KEY = "fodiff.scenario"  # bag custom data: the run's scenario as a parameter file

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


class RecorderNode(TopicTap):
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
        self.writer: Writer | None = Writer(
            self.path, version=9, storage_plugin=StoragePlugin.MCAP
        )
        self.writer.open()
        self.connections: dict[str, Connection] = {}
        self.stamped: set[str] = set()  # topics recorded at their messages' own stamps
        self._chunk_start_ns = 0  # simulated time the open MCAP chunk began at
        self.tap(topics or {}, discover_new=discover_new)

    @property
    def active(self) -> bool:
        return self.writer is not None

    def open_topic(self, topic: str, type_name: str) -> None:
        assert self.writer is not None
        self.connections[topic] = self.writer.add_connection(
            topic, type_name, typestore=self.typestore
        )
        if type_name in STAMPED_TYPES:
            self.stamped.add(topic)

    def on_clock(self, time_ns: int) -> None:
        if time_ns - self._chunk_start_ns >= round(CHUNK_SECONDS * 1e9):
            self._close_chunk(time_ns)

    def _close_chunk(self, time_ns: int) -> None:
        """Write the open MCAP chunk to the file: a crash from now on cannot lose it.

        rosbags' MCAP writer closes a chunk only at 1 MiB, which can hold seconds of a run;
        its ``close_chunk`` is public, so the recorder closes one every CHUNK_SECONDS.
        """
        self._chunk_start_ns = time_ns
        storage = None if self.writer is None else self.writer.storage
        if isinstance(storage, McapWriter) and storage.chunk.bio.tell():
            storage.close_chunk()
            storage.bio.flush()

    def take(self, topic: str, time_ns: int, data: bytes) -> None:
        assert self.writer is not None
        if topic in self.stamped and len(data) >= 4 + _STAMP.size:
            order = "<" if data[1] == 1 else ">"  # CDR_LE or CDR_BE
            sec, nanosec = struct.unpack_from(order + _STAMP.format, data, 4)
            time_ns = max(0, sec * 1_000_000_000 + nanosec)
        self.writer.write(self.connections[topic], time_ns, data)

    def close(self) -> None:
        """Finish the bag (metadata.yaml); the bag is whole after this."""
        if self.writer is not None:
            if self.scenario_yaml is not None:
                self.writer.set_custom_data(SCENARIO_KEY, self.scenario_yaml)
            self.writer.close()
            self.writer = None
