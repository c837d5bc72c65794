#!/usr/bin/env python3
"""Start the fodiff actuator node of one robot (one process), e.g. in its own terminal.

    scripts/run_actuator.py --id 0 --params ros2_ws/src/fodiff_bringup/config/static.yaml
"""

from __future__ import annotations

import argparse
import sys

import _bootstrap  # noqa: F401  (re-executes inside the fodiff environment)
from _node_cli import parse, ros_argv
from fodiff_actuator.actuator_node import ActuatorNode
from fodiff_ros.runner import run_node


def _add_id(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--id", type=int, required=True, help="robot id, 0-based")


def main() -> int:
    options, ros = parse(__doc__.strip().splitlines()[0], sys.argv[1:], _add_id)
    node_args = ["-p", f"robot_id:={options.id}", "-r", f"__node:=actuator_{options.id}"]
    return run_node(ActuatorNode, ros_argv([*ros, *node_args]))


if __name__ == "__main__":
    sys.exit(main())
