#!/usr/bin/env python3
"""Start the fodiff coordinator node (one process), e.g. in its own terminal.

    scripts/run_coordinator.py --params ros2_ws/src/fodiff_bringup/config/static.yaml
"""

from __future__ import annotations

import sys

import _bootstrap  # noqa: F401  (re-executes inside the fodiff environment)
from _node_cli import parse, ros_argv
from fodiff_coordinator.coordinator_node import CoordinatorNode
from fodiff_ros.runner import run_node


def main() -> int:
    _, ros = parse(__doc__.strip().splitlines()[0], sys.argv[1:])
    return run_node(CoordinatorNode, ros_argv(ros))


if __name__ == "__main__":
    sys.exit(main())
