"""An impostor process: for every FieldState it publishes a well-formed SprayCommand of that
step on robot 1's topic, at rate -50 (run by tests/ros/test_impostor.py until stopped)."""

from __future__ import annotations

import contextlib

import rclpy
from fodiff_msgs.msg import FieldState, SprayCommand
from fodiff_ros.graph import FIELD_STATE_TOPIC, spray_topic
from fodiff_ros.qos import LOCKSTEP
from rclpy.executors import ExternalShutdownException

ROBOT = 1
RATE = -50.0


def main() -> None:
    with rclpy.init():
        node = rclpy.create_node("impostor")
        publisher = node.create_publisher(SprayCommand, spray_topic(ROBOT), LOCKSTEP)

        def on_field(state: FieldState) -> None:
            command = SprayCommand(step=state.step, robot_id=ROBOT, rate=RATE)
            command.header = state.header
            command.position.x = command.position.y = 0.5
            publisher.publish(command)

        node.create_subscription(FieldState, FIELD_STATE_TOPIC, on_field, LOCKSTEP)
        with contextlib.suppress(KeyboardInterrupt, ExternalShutdownException):
            rclpy.spin(node)


if __name__ == "__main__":
    main()
