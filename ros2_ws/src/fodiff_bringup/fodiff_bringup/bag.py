"""Read a recorded fodiff bag back into the run's time series.

The bag holds the raw CDR bytes of every message; they are deserialised with rclpy into the
very messages the nodes exchanged and assembled by the monitor's StepAssembler, so a bag
gives back the same ``RunResult`` as the live run (and as the headless driver).
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from fodiff_core.driver import RunResult
from fodiff_core.scenario import Scenario
from fodiff_ros.convert import (
    coverage_snapshot,
    field_snapshot,
    spray_command_data,
)
from fodiff_ros.errors import MessageError
from fodiff_ros.topics import message_class
from rclpy.serialization import deserialize_message
from rosbags.rosbag2 import Reader

from fodiff_bringup.monitor import StepAssembler


def topic_types(path: str | Path) -> dict[str, str]:
    """Topic -> message type of every topic in the bag."""
    with Reader(Path(path)) as reader:
        return {connection.topic: connection.msgtype for connection in reader.connections}


def records(path: str | Path, topics: set[str] | None = None) -> Iterator[tuple[str, int, bytes]]:
    """(topic, timestamp in ns, CDR bytes) of the bag's messages on ``topics`` (None: all)."""
    with Reader(Path(path)) as reader:
        wanted = [
            connection
            for connection in reader.connections
            if topics is None or connection.topic in topics
        ]
        for connection, timestamp, data in reader.messages(connections=wanted):
            yield connection.topic, timestamp, bytes(data)


def messages(path: str | Path) -> Iterator[tuple[str, int, Any]]:
    """(topic, timestamp in ns, rclpy message) of every message in the bag, in bag order."""
    classes = {topic: message_class(kind) for topic, kind in topic_types(path).items()}
    for topic, timestamp, data in records(path):
        yield topic, timestamp, deserialize_message(data, classes[topic])


def read_run(path: str | Path, scenario: Scenario) -> RunResult:
    """The time series of the run recorded in the bag at ``path``.

    Malformed messages (a hostile peer's, which the nodes rejected too) are skipped.
    """
    steps = StepAssembler(scenario)
    for topic, _, message in messages(path):
        with contextlib.suppress(MessageError):
            _add(steps, scenario, topic.strip("/").split("/"), message)
    return steps.result()


def _add(steps: StepAssembler, scenario: Scenario, parts: list[str], message: Any) -> None:
    settings = scenario.field
    if parts == ["field", "state"]:
        steps.add_field(field_snapshot(message, settings.nx, settings.ny, settings.dt))
    elif parts == ["coverage", "state"]:
        steps.add_coverage(coverage_snapshot(message, settings.dt))
    elif len(parts) == 2 and parts[0].startswith("actuator_") and parts[1] == "spray":
        # the robots' states are not needed: their positions come with the commands
        robot_id = int(parts[0].removeprefix("actuator_"))
        steps.add_command(spray_command_data(message, robot_id))
