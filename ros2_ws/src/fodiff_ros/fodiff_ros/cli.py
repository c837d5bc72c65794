"""The command line of a fodiff node process, parsed in one place for every way to start one.

``ros2 run fodiff_field field``, ``python -m fodiff_field.field_node`` and
``scripts/run_field.py`` (likewise coordinator and actuator) take the same arguments:
``--params FILE`` (a ``ros__parameters`` YAML file, e.g. ros2_ws/src/fodiff_bringup/config/
static.yaml) becomes ``--ros-args --params-file FILE``; ``--id N`` (actuators) sets
``robot_id`` and names the node ``actuator_N``; everything after ``--ros-args`` goes to ROS
unchanged, e.g. ``--ros-args -p lockstep.timeout:=3.0``.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path

from fodiff_ros.graph import actuator_node

ROS_ARGS = "--ros-args"


def node_arguments(
    program: str, description: str, argv: Sequence[str], *, robot_id: bool = False
) -> list[str]:
    """The rclpy arguments (program name, then ``--ros-args ...``) of a node's command line.

    Args:
        program: The program name shown in ``--help`` and passed on to rclpy.
        description: One line on what the program starts.
        argv: The arguments after the program name.
        robot_id: Accept ``--id N`` (the actuator).

    Exits with code 2 and a usage message on a bad command line, as argparse does.
    """
    argv = list(argv)
    split = argv.index(ROS_ARGS) if ROS_ARGS in argv else len(argv)
    ours, ros = argv[:split], argv[split + 1 :]
    parser = argparse.ArgumentParser(
        prog=Path(program).name,
        description=description,
        epilog="Arguments after --ros-args go to ROS, e.g. --ros-args -p lockstep.timeout:=3.0",
    )
    parser.add_argument("--params", type=Path, help="ROS 2 parameter file (ros__parameters YAML)")
    if robot_id:
        parser.add_argument(
            "--id", type=int, help="robot id, 0-based (sets robot_id and the node name)"
        )
    options = parser.parse_args(ours)
    if options.params is not None:
        if not options.params.is_file():
            parser.error(f"--params {options.params}: no such file")
        ros = ["--params-file", str(options.params.resolve()), *ros]
    if robot_id and options.id is not None:
        ros += ["-p", f"robot_id:={options.id}", "-r", f"__node:={actuator_node(options.id)}"]
    return [program, ROS_ARGS, *ros] if ros else [program]
