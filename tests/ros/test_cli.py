"""One command line for every way to start a node, and a child that runs its parent's code."""

from __future__ import annotations

import os
from pathlib import Path

import fodiff_field
import fodiff_ros
import pytest
from fodiff_bringup.launch import child_environment, node_commands
from fodiff_ros.cli import ROS_ARGS, node_arguments
from fodiff_ros.graph import actuator_of_topic, node_names, spray_topic
from fodiff_testing.processes import STATIC_YAML

pytestmark = pytest.mark.ros


def test_params_and_id_become_ros_arguments_before_the_users_own() -> None:
    argv = node_arguments(
        "actuator", "an actuator", ["--id", "3", "--params", str(STATIC_YAML),
                                    ROS_ARGS, "-p", "lockstep.timeout:=2.0"],
        robot_id=True,
    )
    assert argv == [
        "actuator", ROS_ARGS, "--params-file", str(STATIC_YAML.resolve()),
        "-p", "lockstep.timeout:=2.0", "-p", "robot_id:=3", "-r", "__node:=actuator_3",
    ]


def test_a_bare_command_line_gives_rclpy_the_program_name_only() -> None:
    assert node_arguments("field", "the field", []) == ["field"]
    assert node_arguments("field", "the field", [ROS_ARGS, "-p", "image_every:=0"]) == [
        "field", ROS_ARGS, "-p", "image_every:=0",
    ]


def test_a_missing_parameter_file_or_an_id_for_the_field_is_a_usage_error(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    with pytest.raises(SystemExit) as stopped:
        node_arguments("field", "the field", ["--params", str(tmp_path / "none.yaml")])
    assert stopped.value.code == 2
    assert "none.yaml: no such file" in capsys.readouterr().err
    with pytest.raises(SystemExit) as stopped:
        node_arguments("field", "the field", ["--id", "1"])
    assert stopped.value.code == 2


def test_the_launcher_starts_each_node_module_with_the_same_command_line() -> None:
    commands = node_commands(STATIC_YAML, [0, 1], ["-p", "a:=1"], ["-p", "b:=2"])
    assert list(commands) == node_names([0, 1])
    assert commands["field"][1:3] == ["-m", "fodiff_field.field_node"]
    assert commands["field"][3:] == ["--params", str(STATIC_YAML), ROS_ARGS,
                                     "-p", "a:=1", "-p", "b:=2"]
    assert commands["actuator_1"][1:] == [
        "-m", "fodiff_actuator.actuator_node", "--id", "1", "--params", str(STATIC_YAML),
        ROS_ARGS, "-p", "a:=1",
    ]


def test_a_child_imports_fodiff_from_where_its_parent_does() -> None:
    environment = child_environment({"PYTHONPATH": os.pathsep.join(["/elsewhere", ""])})
    paths = environment["PYTHONPATH"].split(os.pathsep)
    assert paths[-1] == "/elsewhere"
    assert str(Path(fodiff_field.__file__).parents[1]) in paths[:-1]
    assert str(Path(str(fodiff_ros.__file__)).parents[1]) in paths[:-1]


def test_actuator_topics_name_their_robot() -> None:
    assert actuator_of_topic(spray_topic(12)) == 12
    assert actuator_of_topic("/actuator_x/spray") is None
    assert actuator_of_topic("/field/state") is None
