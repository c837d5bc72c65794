#!/usr/bin/env python3
"""Record a fodiff graph started by hand to a new MCAP bag (see --help).

    python3 scripts/record.py out/bag --scenario ros2_ws/src/fodiff_bringup/config/static.yaml
"""

from __future__ import annotations

import sys

import _bootstrap  # noqa: F401  (sets up if needed and re-executes inside the environment)
from fodiff_bringup.record import main as run


def main() -> int:
    return run(sys.argv[1:])


if __name__ == "__main__":
    sys.exit(main())
