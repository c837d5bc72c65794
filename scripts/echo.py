#!/usr/bin/env python3
"""Print a topic's messages as YAML, like `ros2 topic echo` (see --help).

    python3 scripts/echo.py /field/state --once
    python3 scripts/echo.py /coverage/state --bag out/static_bag --no-arr
"""

from __future__ import annotations

import sys

import _bootstrap  # noqa: F401  (sets up if needed and re-executes inside the environment)
from fodiff_bringup.echo import main as run


def main() -> int:
    return run(sys.argv[1:])


if __name__ == "__main__":
    sys.exit(main())
