"""Record every topic of the graph to an MCAP bag (rosbag2 layout), as raw CDR bytes.

The recorder is a :class:`~fodiff_bringup.tap.TopicTap`: it writes the bytes as they came
with the rosbags library (MCAP storage), stamped with simulated time (the latest /clock),
which makes a bag replayable on simulated time and the same for any process layout. A bag
is never overwritten.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from fodiff_ros.graph import Topic
from rosbags.interfaces import Connection
from rosbags.rosbag2 import StoragePlugin, Writer

from fodiff_bringup.tap import TopicTap

SCENARIO_KEY = "fodiff.scenario"  # bag custom data: the run's scenario as a parameter file


class RecorderNode(TopicTap):
    """Writes every message on every topic to a new MCAP bag at ``path``."""

    def __init__(
        self,
        path: str | Path,
        topics: Mapping[str, Topic] | None = None,
        scenario_yaml: str | None = None,
        **kwargs: Any,
    ) -> None:
        """Open the bag; subscribe at once to ``topics`` (name -> Topic), later to any other.

        ``scenario_yaml`` (the run's parameter file) is stored as the bag's custom data
        ``fodiff.scenario``, so that the bag can be read back without knowing the scenario.
        """
        super().__init__("fodiff_recorder", **kwargs)
        self.path = Path(path)
        self.scenario_yaml = scenario_yaml
        self.writer: Writer | None = Writer(
            self.path, version=9, storage_plugin=StoragePlugin.MCAP
        )
        self.writer.open()
        self.connections: dict[str, Connection] = {}
        self.tap(topics or {})

    @property
    def active(self) -> bool:
        return self.writer is not None

    def open_topic(self, topic: str, type_name: str) -> None:
        assert self.writer is not None
        self.connections[topic] = self.writer.add_connection(
            topic, type_name, typestore=self.typestore
        )

    def take(self, topic: str, time_ns: int, data: bytes) -> None:
        assert self.writer is not None
        self.writer.write(self.connections[topic], time_ns, data)

    def close(self) -> None:
        """Finish the bag (metadata.yaml); the bag is whole after this."""
        if self.writer is not None:
            if self.scenario_yaml is not None:
                self.writer.set_custom_data(SCENARIO_KEY, self.scenario_yaml)
            self.writer.close()
            self.writer = None
