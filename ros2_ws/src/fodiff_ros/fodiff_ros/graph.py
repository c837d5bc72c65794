"""The fodiff ROS graph, named once: its nodes, its topics, their message types and QoS.

Every node, tool and test takes these names from here, so a topic is renamed in one place.
Topic names are absolute (``/field/state``), as a bag and ``ros2 topic echo`` show them. See
docs/architecture.md for who publishes and who subscribes to each.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from typing import TYPE_CHECKING, NamedTuple

if TYPE_CHECKING:  # the names import without rclpy: the headless driver's tools use them
    from rclpy.qos import QoSProfile

FIELD_NODE = "field"
COORDINATOR_NODE = "coordinator"
ACTUATOR_NODE = "actuator"  # the name of an actuator node whose robot id is not known yet
MONITOR_NODE = "fodiff_monitor"

CLOCK_TOPIC = "/clock"
FIELD_STATE_TOPIC = "/field/state"
FIELD_IMAGE_TOPIC = "/field/image"
COVERAGE_STATE_TOPIC = "/coverage/state"
COVERAGE_MARKERS_TOPIC = "/coverage/markers"
EVENTS_TOPIC = "/events"  # RunEvent: robots lost and rejoined, messages refused


class Topic(NamedTuple):
    """One topic of the graph: its absolute name, ROS message type and publisher QoS."""

    name: str
    type_name: str
    qos: QoSProfile


def actuator_node(robot_id: int) -> str:
    """The node name of robot ``robot_id``'s actuator."""
    return f"{ACTUATOR_NODE}_{robot_id}"


def actuator_state_topic(robot_id: int) -> str:
    """Robot ``robot_id``'s ActuatorState topic (position and velocity at each step)."""
    return f"/{actuator_node(robot_id)}/state"


def spray_topic(robot_id: int) -> str:
    """Robot ``robot_id``'s SprayCommand topic (its spray rate over each step)."""
    return f"/{actuator_node(robot_id)}/spray"


_ACTUATOR_TOPIC = re.compile(r"^/actuator_(\d+)/")


def actuator_of_topic(topic: str) -> int | None:
    """The robot id of an actuator's topic (``/actuator_3/spray`` -> 3); None for any other."""
    match = _ACTUATOR_TOPIC.match(topic)
    return None if match is None else int(match.group(1))


def node_names(robot_ids: Iterable[int]) -> list[str]:
    """The graph's node names in lockstep order: field, coordinator, actuators by id."""
    return [FIELD_NODE, COORDINATOR_NODE, *(actuator_node(i) for i in sorted(robot_ids))]


def graph_topics(robot_count: int) -> dict[str, Topic]:
    """Every topic the graph of ``robot_count`` robots publishes, by absolute name."""
    from fodiff_ros.qos import LATEST, LOCKSTEP  # noqa: PLC0415 (rclpy: only where QoS is used)

    topics = [
        Topic(CLOCK_TOPIC, "rosgraph_msgs/msg/Clock", LATEST),
        Topic(FIELD_STATE_TOPIC, "fodiff_msgs/msg/FieldState", LOCKSTEP),
        Topic(FIELD_IMAGE_TOPIC, "sensor_msgs/msg/Image", LATEST),
        Topic(COVERAGE_STATE_TOPIC, "fodiff_msgs/msg/CoverageState", LOCKSTEP),
        Topic(COVERAGE_MARKERS_TOPIC, "visualization_msgs/msg/MarkerArray", LATEST),
        Topic(EVENTS_TOPIC, "fodiff_msgs/msg/RunEvent", LOCKSTEP),
    ]
    for robot_id in range(robot_count):
        topics += [
            Topic(actuator_state_topic(robot_id), "fodiff_msgs/msg/ActuatorState", LOCKSTEP),
            Topic(spray_topic(robot_id), "fodiff_msgs/msg/SprayCommand", LOCKSTEP),
        ]
    return {topic.name: topic for topic in topics}
