#!/usr/bin/env python3
"""Republish a recorded bag, paced by simulated time, like `ros2 bag play --clock` (see --help).

    python3 scripts/replay.py out/static_bag --rate 2
"""

from __future__ import annotations

import sys

import _bootstrap  # noqa: F401  (sets up if needed and re-executes inside the environment)
from fodiff_bringup.replay import main as run


def main() -> int:
    return run(sys.argv[1:])


if __name__ == "__main__":
    sys.exit(main())
