"""Node parameters: declared with type, range and description; bad values stop the node."""

from __future__ import annotations

import os
import subprocess
import sys
from typing import Any

import pytest
from fodiff_actuator.actuator_node import ActuatorNode
from fodiff_field.field_node import FieldNode
from fodiff_ros.graph import actuator_state_topic, spray_topic
from fodiff_testing.processes import SCRIPTS, STATIC_YAML, run_script, stop
from fodiff_testing.waiting import spin_until
from rcl_interfaces.msg import ParameterType
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter

pytestmark = pytest.mark.ros

def run_node_script(script: str, *args: str) -> subprocess.CompletedProcess[str]:
    return run_script(script, "--params", str(STATIC_YAML), *args, timeout=60.0)


def test_parameters_are_declared_with_type_range_and_description(rclpy_context: Any) -> None:
    node = FieldNode(context=rclpy_context)
    try:
        alpha = node.describe_parameter("field.alpha")
        assert alpha.type == ParameterType.PARAMETER_DOUBLE
        interval = alpha.floating_point_range[0]
        assert (interval.from_value, interval.to_value) == (0.0, 1.0)
        assert "(0.0, 1.0)" in alpha.additional_constraints
        assert alpha.description
        grid = node.describe_parameter("field.nx")
        assert grid.type == ParameterType.PARAMETER_INTEGER
        assert grid.integer_range[0].from_value == 2
        assert node.get_parameter("field.alpha").value == 0.7
    finally:
        node.destroy_node()


@pytest.mark.parametrize(
    ("script", "args", "named"),
    [
        ("run_field.py", ["--ros-args", "-p", "field.alpha:=1.5"], "field.alpha"),
        ("run_field.py", ["--ros-args", "-p", "field.alpha:=1"], "field.alpha"),
        ("run_coordinator.py", ["--ros-args", "-p", "field.k:=-0.01"], "field.k"),
        ("run_actuator.py", ["--id", "7"], "robot_id"),
        ("run_actuator.py", ["--id", "0", "--ros-args", "-p", "initial_position:=[1.5, 0.2]"],
         "initial_position"),
        (
            "run_actuator.py",
            ["--id", "0", "--ros-args", "-p",
             "robots.initial_positions:=[0.33, 0.33, 0.33, 0.66, 0.66, 0.33, 0.66, 1.2]"],
            "robots.initial_positions",
        ),
        ("run_field.py", ["--ros-args", "-p", "no_such.parameter:=1.0"], "no_such.parameter"),
    ],
)
def test_bad_parameter_stops_the_node_naming_it(script: str, args: list[str], named: str) -> None:
    completed = run_node_script(script, *args)
    assert completed.returncode == 2, completed.stderr
    assert named in completed.stderr
    assert "allowed" in completed.stderr or "unknown" in completed.stderr


def test_second_actuator_with_the_same_robot_id_stops(rclpy_context: Any) -> None:
    watcher = Node("duplicate_watcher", context=rclpy_context)
    executor = SingleThreadedExecutor(context=rclpy_context)
    executor.add_node(watcher)
    first = subprocess.Popen(
        [sys.executable, str(SCRIPTS / "run_actuator.py"), "--id", "1",
         "--params", str(STATIC_YAML), "--ros-args", "-p", "lockstep.startup_timeout:=60.0",
         "-p", "duplicate_check:=0.0"],
        env=dict(os.environ),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        # the first one skips its own duplicate check and announces itself: its spray topic
        assert spin_until(
            executor, lambda: watcher.count_publishers(spray_topic(1)) == 1, timeout=60.0
        )
        assert first.poll() is None
        second = run_node_script(
            "run_actuator.py", "--id", "1", "--ros-args", "-p", "duplicate_check:=5.0"
        )
        assert second.returncode == 2, second.stderr
        assert "robot_id = 1 is already used" in second.stderr
        assert first.poll() is None  # the first one is not disturbed
    finally:
        stop(first)
        executor.shutdown()
        watcher.destroy_node()


@pytest.mark.parametrize(("duplicate_check", "offered"), [(60.0, 0), (0.0, 1)])
def test_an_actuator_offers_its_spray_topic_only_once_it_has_announced(
    rclpy_context: Any, duplicate_check: float, offered: int
) -> None:
    # The field starts stepping once it has found every robot's spray publisher: a robot
    # still checking for a duplicate id must not have one, or step 0 waits for its state.
    node = ActuatorNode(
        context=rclpy_context,
        parameter_overrides=[Parameter("duplicate_check", value=duplicate_check)],
    )
    try:
        assert node.announced == bool(offered)
        assert node.count_publishers(actuator_state_topic(0)) == 1
        assert node.count_publishers(spray_topic(0)) == offered
    finally:
        node.destroy_node()
