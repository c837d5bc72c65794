#!/usr/bin/env python3
"""Write the complete chunks of a bag cut short by a crash as a finished bag (see --help).

    python3 scripts/bag_repair.py out/crashed_bag out/repaired_bag
"""

from __future__ import annotations

import sys

import _bootstrap  # noqa: F401  (sets up if needed and re-executes inside the environment)
from fodiff_bringup.bag_recovery import main as run


def main() -> int:
    return run(sys.argv[1:])


if __name__ == "__main__":
    sys.exit(main())
