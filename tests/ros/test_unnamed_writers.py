"""The race of writer pinning, forced over DDS: an impostor publishes on a robot's topic before
the ROS graph names its node. Its spray is held aside (the executor goes on), then refused and
counted once the graph names it; the robot's own spray, as unnamed, is taken."""

from __future__ import annotations

from types import SimpleNamespace
from typing import Any

import pytest
import rclpy
from fodiff_core.system import SprayCommandData
from fodiff_msgs.msg import SprayCommand
from fodiff_ros.convert import spray_command_data
from fodiff_ros.executors import make_executor
from fodiff_ros.graph import actuator_node, spray_topic
from fodiff_ros.pinning import UNKNOWN_NODE
from fodiff_ros.qos import LOCKSTEP
from fodiff_ros.transport import TransportNode
from fodiff_testing.waiting import spin_until

pytestmark = pytest.mark.ros

ROBOT, OTHER = 8, 9


def _spray(robot_id: int, rate: float) -> SprayCommand:
    command = SprayCommand(step=0, robot_id=robot_id, rate=rate)
    command.position.x = command.position.y = 0.5
    return command


def test_an_impostor_publishing_before_its_name_is_known_is_refused_and_the_robot_taken(
    rclpy_context: Any, monkeypatch: pytest.MonkeyPatch
) -> None:
    listener = TransportNode("listener", context=rclpy_context)
    robot = rclpy.create_node(actuator_node(ROBOT), context=rclpy_context)
    impostor = rclpy.create_node("impostor", context=rclpy_context)
    executor = make_executor(rclpy_context)
    executor.add_node(listener)
    try:
        taken: list[SprayCommandData] = []
        unpinned: list[SprayCommandData] = []
        topic = spray_topic(ROBOT)
        listener.listen(
            SprayCommand, topic, LOCKSTEP, taken.append, spray_command_data, ROBOT,
            writer=actuator_node(ROBOT),
        )
        listener.listen(
            SprayCommand, spray_topic(OTHER), LOCKSTEP, unpinned.append, spray_command_data, OTHER
        )
        named = False
        graph = listener.get_publishers_info_by_topic

        def lagging(name: str) -> list[Any]:
            """The graph before the writers' node lists arrive: every node unnamed."""
            endpoints = graph(name)
            if named:
                return endpoints
            return [
                SimpleNamespace(endpoint_gid=each.endpoint_gid, node_name=UNKNOWN_NODE)
                for each in endpoints
            ]

        monkeypatch.setattr(listener, "get_publishers_info_by_topic", lagging)
        impostor.create_publisher(SprayCommand, topic, LOCKSTEP).publish(_spray(ROBOT, -50.0))
        robot.create_publisher(SprayCommand, topic, LOCKSTEP).publish(_spray(ROBOT, -1.0))
        assert spin_until(executor, lambda: listener.pins.awaiting_names == 2, timeout=20.0)
        # the executor is not blocked while they wait: another topic's message comes through
        other = robot.create_publisher(SprayCommand, spray_topic(OTHER), LOCKSTEP)
        other.publish(_spray(OTHER, -2.0))
        assert spin_until(executor, lambda: len(unpinned) == 1, timeout=20.0)
        assert (taken, listener.rejected[topic], listener.pins.awaiting_names) == ([], 0, 2)
        assert topic not in listener.pins.pinned

        named = True  # discovery catches up
        assert spin_until(
            executor, lambda: len(taken) == 1 and listener.rejected[topic] == 1, timeout=20.0
        )
        assert taken[0].rate == -1.0
        assert listener.pins.awaiting_names == 0
        robot_writer = [
            bytes(each.endpoint_gid)
            for each in graph(topic)
            if each.node_name == actuator_node(ROBOT)
        ]
        assert [listener.pins.pinned[topic]] == robot_writer
    finally:
        executor.shutdown()
        for node in (impostor, robot, listener):
            node.destroy_node()
