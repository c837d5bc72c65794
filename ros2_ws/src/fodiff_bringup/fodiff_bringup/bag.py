"""Read a recorded fodiff bag back into the run's time series.

The bag holds the raw CDR bytes of every message. ``read_run`` decodes the lockstep topics
as the nodes do and assembles them with the monitor's StepAssembler, so a bag gives back the
same ``RunResult`` as the live run (and as the headless driver); ``messages`` gives rclpy's
message objects of every topic, for tools that print them.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterator
from functools import cache
from pathlib import Path
from typing import Any

from fodiff_core.driver import RunResult
from fodiff_core.scenario import Scenario
from fodiff_core.sensing import FieldReadings
from fodiff_ros.convert import (
    coverage_snapshot,
    field_snapshot,
    spray_command_data,
)
from fodiff_ros.errors import MessageError
from fodiff_ros.events import RunEventData, run_event_data
from fodiff_ros.graph import (
    COVERAGE_STATE_TOPIC,
    EVENTS_TOPIC,
    FIELD_STATE_TOPIC,
    actuator_of_topic,
    graph_topics,
    spray_topic,
)
from fodiff_ros.introspection import message_class
from fodiff_ros.wire import decode
from rclpy.serialization import deserialize_message
from rosbags.rosbag2 import Reader

from fodiff_bringup.bag_recovery import Recovered, finished, recover, warn_recovered
from fodiff_bringup.monitor import StepAssembler


def topic_types(path: str | Path) -> dict[str, str]:
    """Topic -> message type of every topic in the bag (of its complete chunks if cut)."""
    if not finished(path):
        return {topic: kind for topic, kind, _ in _recovered(Path(path)).topics.values()}
    with Reader(Path(path)) as reader:
        return {connection.topic: connection.msgtype for connection in reader.connections}


@cache
def _recovered(path: Path) -> Recovered:
    """The complete chunks of a bag cut short, read once; says on stderr how much."""
    recovered = recover(path)
    warn_recovered(recovered, path, "bag")
    return recovered


def records(path: str | Path, topics: set[str] | None = None) -> Iterator[tuple[str, int, bytes]]:
    """(topic, timestamp in ns, CDR bytes) of the bag's messages on ``topics`` (None: all).

    A bag cut short by a crash (no metadata.yaml) gives the messages of its complete chunks.
    """
    if not finished(path):
        for topic, timestamp, data in _recovered(Path(path)).records:
            if topics is None or topic in topics:
                yield topic, timestamp, data
        return
    with Reader(Path(path)) as reader:
        wanted = [
            connection
            for connection in reader.connections
            if topics is None or connection.topic in topics
        ]
        for connection, timestamp, data in reader.messages(connections=wanted):
            yield connection.topic, timestamp, bytes(data)


def messages(path: str | Path) -> Iterator[tuple[str, int, Any]]:
    """(topic, timestamp in ns, rclpy message) of every message in the bag, in bag order.

    Records that are no message of their topic's type (a hostile peer's bytes, which the
    recorder keeps as they came) are left out.
    """
    classes = {topic: message_class(kind) for topic, kind in topic_types(path).items()}
    for topic, timestamp, data in records(path):
        try:
            message = deserialize_message(data, classes[topic])
        except Exception:  # rclpy raises its RMWError for bytes it cannot decode
            continue
        yield topic, timestamp, message


def read_run(path: str | Path, scenario: Scenario) -> RunResult:
    """The time series of the run recorded in the bag at ``path``.

    Malformed messages (a hostile peer's, which the nodes rejected too) are skipped, also
    bytes that are no message at all: the lockstep topics are decoded as the nodes decode
    them (``fodiff_ros.wire``).
    """
    steps = StepAssembler(scenario)
    types = topic_types(path)
    for topic, _, data in records(path):
        add = _adder(steps, scenario, topic)
        if add is not None:
            with contextlib.suppress(MessageError):
                add(decode(data, types[topic]))
    return steps.result()


def run_events(path: str | Path, robot_count: int) -> list[RunEventData]:
    """The run's events (robots lost and rejoined, refusals) recorded in the bag, in order."""
    type_name = graph_topics(robot_count)[EVENTS_TOPIC].type_name
    found = []
    for _, _, data in records(path, {EVENTS_TOPIC}):
        with contextlib.suppress(MessageError):
            found.append(run_event_data(decode(data, type_name), robot_count))
    return found


def _adder(
    steps: StepAssembler, scenario: Scenario, topic: str
) -> Callable[[Any], None] | None:
    """What takes a message of ``topic`` into ``steps`` (None: not needed)."""
    settings = scenario.field
    if topic == FIELD_STATE_TOPIC:
        nx, ny = FieldReadings.of(scenario).subdivisions
        return lambda message: steps.add_field(field_snapshot(message, nx, ny, settings.dt))
    if topic == COVERAGE_STATE_TOPIC:
        return lambda message: steps.add_coverage(coverage_snapshot(message, settings.dt))
    if topic == EVENTS_TOPIC:  # the field's losses: the sprays not to wait for
        return lambda message: steps.add_event(run_event_data(message, scenario.robots.count))
    robot_id = actuator_of_topic(topic)
    if robot_id is not None and topic == spray_topic(robot_id):
        # the robots' states are not needed: their positions come with the commands
        return lambda message: steps.add_command(spray_command_data(message, robot_id))
    return None
