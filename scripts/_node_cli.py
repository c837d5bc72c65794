"""Command line shared by the run_<node>.py entry scripts.

``--params FILE`` (a ``ros__parameters`` YAML file, e.g. ros2_ws/src/fodiff_bringup/config/
static.yaml) becomes ``--ros-args --params-file FILE``; everything after ``--ros-args`` is
passed to ROS unchanged, e.g. ``--ros-args -p lockstep.timeout:=3.0``.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

ROS_ARGS = "--ros-args"


def parse(
    description: str,
    argv: Sequence[str],
    add_arguments: Callable[[argparse.ArgumentParser], None] | None = None,
) -> tuple[argparse.Namespace, list[str]]:
    """Parse our options; return them and the ROS arguments."""
    argv = list(argv)
    ros = argv[argv.index(ROS_ARGS) + 1 :] if ROS_ARGS in argv else []
    ours = argv[: argv.index(ROS_ARGS)] if ROS_ARGS in argv else argv
    parser = argparse.ArgumentParser(
        description=description,
        epilog="Arguments after --ros-args go to ROS, e.g. --ros-args -p lockstep.timeout:=3.0",
    )
    parser.add_argument("--params", type=Path, help="ROS 2 parameter file (ros__parameters YAML)")
    if add_arguments is not None:
        add_arguments(parser)
    options = parser.parse_args(ours)
    if options.params is not None:
        if not options.params.is_file():
            parser.error(f"--params {options.params}: no such file")
        ros = ["--params-file", str(options.params.resolve()), *ros]
    return options, ros


def ros_argv(ros: Sequence[str]) -> list[str]:
    """argv for rclpy.init: program name, then the ROS arguments."""
    return [sys.argv[0], ROS_ARGS, *ros] if ros else [sys.argv[0]]
